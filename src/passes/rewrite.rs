use crate::ir::{Function, Op, Operand, ValueId};

/// What an operation of the old body became.
#[derive(Clone)]
enum Mapped {
    Scalar(Operand),
    Call(ValueId),
}

/// Builds a new body while the old one is walked in order.
pub struct Rewriter {
    body: Vec<Op>,
    map: Vec<Mapped>,
}

impl Rewriter {
    /// Appends `op` to the new body.
    pub fn emit(&mut self, op: Op) -> Operand {
        self.body.push(op);
        Operand::Value(self.body.len() - 1)
    }

    /// An operation already in the new body.
    pub fn op(&self, id: ValueId) -> &Op {
        &self.body[id]
    }

    fn remap(&self, o: &Operand) -> Operand {
        match o {
            Operand::Value(v) => match &self.map[*v] {
                Mapped::Scalar(x) => x.clone(),
                Mapped::Call(_) => panic!("a call result used as a scalar"),
            },
            Operand::Element { call, component } => match &self.map[*call] {
                Mapped::Call(new) => Operand::Element {
                    call: *new,
                    component: *component,
                },
                Mapped::Scalar(_) => panic!("a scalar used as a call result"),
            },
            other => other.clone(),
        }
    }
}

/// Rewrites `function` one operation at a time: `transform` gets each
/// arithmetic operation with operands already mapped, and returns what the
/// old value becomes. Calls are copied.
pub fn rewrite(
    function: &Function,
    transform: impl FnMut(&mut Rewriter, Op) -> Operand,
) -> Function {
    rewrite_live(function, &vec![true; function.body.len()], transform)
}

/// [`rewrite`] that drops the operations not marked `live`.
pub fn rewrite_live(
    function: &Function,
    live: &[bool],
    mut transform: impl FnMut(&mut Rewriter, Op) -> Operand,
) -> Function {
    rewrite_indexed(function, live, |rw, _, op| transform(rw, op))
}

/// [`rewrite_live`] whose `transform` also gets the old value's id.
pub fn rewrite_indexed(
    function: &Function,
    live: &[bool],
    mut transform: impl FnMut(&mut Rewriter, ValueId, Op) -> Operand,
) -> Function {
    let mut rw = Rewriter {
        body: Vec::with_capacity(function.body.len()),
        map: Vec::new(),
    };
    for (id, (op, &live)) in function.body.iter().zip(live).enumerate() {
        if !live {
            // Nothing live refers to it.
            rw.map.push(Mapped::Scalar(
                Operand::Const(crate::exact::Radical::zero()),
            ));
            continue;
        }
        let op = op.map_operands(|o| rw.remap(o));
        let mapped = match op {
            Op::Call { .. } => {
                rw.body.push(op);
                Mapped::Call(rw.body.len() - 1)
            }
            arithmetic => Mapped::Scalar(transform(&mut rw, id, arithmetic)),
        };
        rw.map.push(mapped);
    }
    let outputs = function.outputs.iter().map(|o| rw.remap(o)).collect();
    Function {
        id: function.id,
        doc: function.doc.clone(),
        params: function.params.clone(),
        result: function.result,
        body: rw.body,
        outputs,
    }
}
