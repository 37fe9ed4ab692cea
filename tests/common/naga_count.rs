//! Arithmetic of a naga module, counted the way `shgen::ir::OpCount` counts the IR.

use std::collections::HashMap;

use shgen::ir::OpCount;

/// Handles of the functions `block` calls, in order.
fn calls(block: &naga::Block) -> Vec<naga::Handle<naga::Function>> {
    block
        .iter()
        .filter_map(|statement| match statement {
            naga::Statement::Call { function, .. } => Some(*function),
            _ => None,
        })
        .collect()
}

/// Binary add/sub/mul/div and fma expressions of each function by name,
/// callees included once per call.
pub fn naga_counts(module: &naga::Module) -> HashMap<String, OpCount> {
    let mut counts: HashMap<naga::Handle<naga::Function>, OpCount> = HashMap::new();
    let mut named = HashMap::new();
    for (handle, function) in module.functions.iter() {
        let mut count = OpCount::default();
        for (_, expression) in function.expressions.iter() {
            match expression {
                naga::Expression::Binary { op, .. } => match op {
                    naga::BinaryOperator::Multiply => count.mul += 1,
                    naga::BinaryOperator::Add | naga::BinaryOperator::Subtract => count.add += 1,
                    naga::BinaryOperator::Divide => count.div += 1,
                    _ => {}
                },
                naga::Expression::Math {
                    fun: naga::MathFunction::Fma,
                    ..
                } => count.fma += 1,
                _ => {}
            }
        }
        for callee in calls(&function.body) {
            count = count + counts[&callee];
        }
        counts.insert(handle, count);
        named.insert(function.name.clone().unwrap(), count);
    }
    named
}

/// Names of the functions reachable from `root` by calls, `root` included.
pub fn reachable_from(module: &naga::Module, root: &str) -> Vec<String> {
    let (start, _) = module
        .functions
        .iter()
        .find(|(_, f)| f.name.as_deref() == Some(root))
        .unwrap_or_else(|| panic!("no function {root}"));
    let mut seen = vec![start];
    let mut stack = vec![start];
    while let Some(handle) = stack.pop() {
        for callee in calls(&module.functions[handle].body) {
            if !seen.contains(&callee) {
                seen.push(callee);
                stack.push(callee);
            }
        }
    }
    let mut names: Vec<String> = seen
        .into_iter()
        .map(|h| module.functions[h].name.clone().unwrap())
        .collect();
    names.sort();
    names
}
