//! The descriptor bindings of a SPIR-V module, read from its words, so that
//! any compute shader (naga's or glslang's) gets a matching pipeline layout.

use std::collections::HashMap;

use ash::vk;

use crate::error::{Error, Result};

/// One buffer binding the shader declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub set: u32,
    pub binding: u32,
    pub kind: vk::DescriptorType,
}

// SPIR-V opcodes, decorations and storage classes (the SPIR-V spec, §3).
const OP_TYPE_POINTER: u32 = 32;
const OP_VARIABLE: u32 = 59;
const OP_DECORATE: u32 = 71;
const DECORATION_BUFFER_BLOCK: u32 = 3;
const DECORATION_BINDING: u32 = 33;
const DECORATION_DESCRIPTOR_SET: u32 = 34;
const STORAGE_UNIFORM: u32 = 2;
const STORAGE_STORAGE_BUFFER: u32 = 12;
const MAGIC: u32 = 0x0723_0203;

/// The uniform and storage buffers of `words`, by set and binding.
pub fn bindings(words: &[u32]) -> Result<Vec<Binding>> {
    if words.len() < 5 || words[0] != MAGIC {
        return Err(Error::usage("not a SPIR-V module (no magic number)"));
    }
    let mut buffer_blocks = Vec::new();
    let mut sets: HashMap<u32, u32> = HashMap::new();
    let mut numbers: HashMap<u32, u32> = HashMap::new();
    // Pointer type → (storage class, pointee).
    let mut pointers: HashMap<u32, (u32, u32)> = HashMap::new();
    let mut variables = Vec::new();
    let mut at = 5;
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        let opcode = words[at] & 0xffff;
        if count == 0 || at + count > words.len() {
            return Err(Error::usage("a truncated SPIR-V instruction"));
        }
        let operands = &words[at + 1..at + count];
        match (opcode, operands) {
            (OP_DECORATE, [target, DECORATION_BUFFER_BLOCK, ..]) => buffer_blocks.push(*target),
            (OP_DECORATE, [target, DECORATION_DESCRIPTOR_SET, set, ..]) => {
                sets.insert(*target, *set);
            }
            (OP_DECORATE, [target, DECORATION_BINDING, number, ..]) => {
                numbers.insert(*target, *number);
            }
            (OP_TYPE_POINTER, [id, class, pointee, ..]) => {
                pointers.insert(*id, (*class, *pointee));
            }
            (OP_VARIABLE, [ty, id, class, ..])
                if *class == STORAGE_UNIFORM || *class == STORAGE_STORAGE_BUFFER =>
            {
                variables.push((*ty, *id, *class));
            }
            _ => {}
        }
        at += count;
    }
    let mut found: Vec<Binding> = variables
        .into_iter()
        .filter_map(|(ty, id, class)| {
            let (set, binding) = (*sets.get(&id)?, *numbers.get(&id)?);
            let pointee = pointers.get(&ty).map(|&(_, p)| p);
            let storage = class == STORAGE_STORAGE_BUFFER
                || pointee.is_some_and(|p| buffer_blocks.contains(&p));
            let kind = if storage {
                vk::DescriptorType::STORAGE_BUFFER
            } else {
                vk::DescriptorType::UNIFORM_BUFFER
            };
            Some(Binding { set, binding, kind })
        })
        .collect();
    found.sort_by_key(|b| (b.set, b.binding));
    Ok(found)
}
