//! The call graph of a naga module.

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

/// Names of the functions reachable from `roots` by calls, the roots included.
pub fn reachable_from(module: &naga::Module, roots: &[&str]) -> Vec<String> {
    let starts: Vec<_> = roots
        .iter()
        .map(|root| {
            module
                .functions
                .iter()
                .find(|(_, f)| f.name.as_deref() == Some(*root))
                .unwrap_or_else(|| panic!("no function {root}"))
                .0
        })
        .collect();
    let mut seen = starts.clone();
    let mut stack = starts;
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

/// Asserts that every native and function of `module` counts the same
/// arithmetic in the IR as in `parsed`, its emitted WGSL (prefix `sh_`),
/// and returns the IR counts.
pub fn assert_counts_agree(
    module: &shgen::ir::Module,
    parsed: &naga::Module,
    context: &str,
) -> std::collections::HashMap<shgen::ir::FunctionId, shgen::ir::OpCount> {
    let ir = shgen::ir::OpCount::of_module(module);
    let naga = shgen::report::ops::naga_counts(parsed);
    for (id, _, _) in module.signatures() {
        assert_eq!(ir[&id], naga[&format!("sh_{id}")], "{context} {id}");
    }
    ir
}
