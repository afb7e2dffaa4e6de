//! The hash-consed arena: storage, interning, the node limit, and graph queries.

use super::hash::FxMap;
use super::node::{Id, Node, Op, SymId};
use super::{ops, SymError};

/// Default node limit of [`Arena::new`]: far above any controller law, low enough that a
/// blow-up is reported in milliseconds rather than exhausting memory.
pub const DEFAULT_LIMIT: usize = 100_000;

/// A hash-consed expression DAG (see the [module docs](super)).
#[derive(Clone, Debug)]
pub struct Arena {
    pub(crate) nodes: Vec<Node>,
    /// Tree cost of every node (saturating), computed at creation; guides simplification.
    pub(crate) cost: Vec<u64>,
    memo: FxMap<Node, Id>,
    names: Vec<String>,
    name_ids: FxMap<String, SymId>,
    sym_nodes: Vec<Id>,
    limit: usize,
    poison: Option<Id>,
    /// Nodes on which no simplification rule improves (rules are pure, so this never goes stale).
    pub(crate) stable: Vec<bool>,
}

impl Default for Arena {
    fn default() -> Self {
        Arena::new()
    }
}

impl Arena {
    /// An empty arena with the default node limit ([`DEFAULT_LIMIT`]).
    pub fn new() -> Arena {
        Arena::with_limit(DEFAULT_LIMIT)
    }

    /// An empty arena that holds at most `max_nodes` nodes.
    pub fn with_limit(max_nodes: usize) -> Arena {
        Arena {
            nodes: Vec::new(),
            cost: Vec::new(),
            memo: FxMap::default(),
            names: Vec::new(),
            name_ids: FxMap::default(),
            sym_nodes: Vec::new(),
            limit: max_nodes,
            poison: None,
            stable: Vec::new(),
        }
    }

    /// The node limit.
    pub fn limit(&self) -> usize {
        self.limit
    }

    /// Number of nodes stored (all expressions together).
    pub fn len(&self) -> usize {
        self.nodes.len() - usize::from(self.poison.is_some())
    }

    /// Whether the arena holds no node.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The node behind an id.
    ///
    /// # Panics
    /// If `id` comes from another arena and is out of range (a programming error, not input).
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// The operator of a node.
    pub fn op(&self, id: Id) -> Op {
        self.nodes[id.index()].op
    }

    /// The children of a node.
    pub fn children(&self, id: Id) -> &[Id] {
        self.nodes[id.index()].children()
    }

    /// `Err(SizeLimit)` once any construction hit the node limit.
    pub fn check(&self) -> Result<(), SymError> {
        match self.poison {
            Some(_) => Err(self.size_error()),
            None => Ok(()),
        }
    }

    /// `Err(SizeLimit)` if `e` was built from a construction past the node limit.
    pub fn check_expr(&self, e: Id) -> Result<Id, SymError> {
        self.valid(e)?;
        if self.is_poison(e) {
            Err(self.size_error())
        } else {
            Ok(e)
        }
    }

    pub(crate) fn valid(&self, e: Id) -> Result<(), SymError> {
        if e.index() < self.nodes.len() {
            Ok(())
        } else {
            Err(SymError::ForeignId(e.0))
        }
    }

    pub(crate) fn size_error(&self) -> SymError {
        SymError::SizeLimit { limit: self.limit }
    }

    /// Whether `e` is the poison node (the result of exceeding the node limit).
    pub fn is_poison(&self, e: Id) -> bool {
        self.poison == Some(e)
    }

    pub(crate) fn poison_id(&mut self) -> Id {
        if let Some(p) = self.poison {
            return p;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(Node {
            op: Op::Poison,
            args: [Id::NONE; 2],
        });
        self.cost.push(0);
        self.poison = Some(id);
        id
    }

    /// Interns a node without any simplification (the constructors' last step).
    pub(crate) fn mk(&mut self, op: Op, args: [Id; 2]) -> Id {
        let n = op.arity();
        if let Some(p) = self.poison {
            if args[..n].contains(&p) {
                return p;
            }
        }
        let mut args = args;
        for a in &mut args[n..] {
            *a = Id::NONE;
        }
        let node = Node { op, args };
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        if self.len() >= self.limit {
            return self.poison_id();
        }
        let mut cost = ops::cost(op);
        for a in &args[..n] {
            cost = cost.saturating_add(self.cost[a.index()]);
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(node);
        self.cost.push(cost);
        self.memo.insert(node, id);
        id
    }

    /// A constant (`-0.0` is stored as `0.0`).
    pub fn num(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.mk(Op::Num(v.to_bits()), [Id::NONE; 2])
    }

    /// The symbol called `name` (the same id for the same name).
    pub fn sym(&mut self, name: &str) -> Id {
        if let Some(s) = self.name_ids.get(name) {
            return self.sym_nodes[s.0 as usize];
        }
        let s = SymId(self.names.len() as u32);
        let id = self.mk(Op::Sym(s), [Id::NONE; 2]);
        if self.is_poison(id) {
            return id;
        }
        self.names.push(name.to_owned());
        self.name_ids.insert(name.to_owned(), s);
        self.sym_nodes.push(id);
        id
    }

    /// The name of a symbol node (`None` for any other node).
    pub fn sym_name(&self, id: Id) -> Option<&str> {
        match self.nodes.get(id.index())?.op {
            Op::Sym(s) => Some(&self.names[s.0 as usize]),
            _ => None,
        }
    }

    /// Every symbol name created in this arena (the description's names and the derived ones
    /// such as `e1`, `x1d`): generated code may bind a local without the reserved `__` prefix
    /// only under one of these names (tested in `tests/tests/hygiene.rs`).
    pub fn symbol_names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// The symbol called `name` if it has been created.
    pub fn lookup_sym(&self, name: &str) -> Option<Id> {
        self.name_ids
            .get(name)
            .map(|s| self.sym_nodes[s.0 as usize])
    }

    /// The value of a constant node.
    pub fn as_const(&self, e: Id) -> Option<f64> {
        self.nodes.get(e.index())?.as_num()
    }

    pub(crate) fn is_num(&self, e: Id, v: f64) -> bool {
        self.as_const(e) == Some(v)
    }

    /// All nodes reachable from `roots`, in ascending (topological) order. A loop, not recursion.
    pub(crate) fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let bound = roots
            .iter()
            .filter(|r| r.index() < self.nodes.len())
            .map(|r| r.index() + 1)
            .max()
            .unwrap_or(0);
        let mut seen = vec![false; bound];
        let mut stack: Vec<Id> = Vec::new();
        let mut out = Vec::new();
        for &r in roots {
            if r.index() < bound && !seen[r.index()] {
                seen[r.index()] = true;
                stack.push(r);
            }
        }
        while let Some(id) = stack.pop() {
            out.push(id);
            for &c in self.nodes[id.index()].children() {
                if !seen[c.index()] {
                    seen[c.index()] = true;
                    stack.push(c);
                }
            }
        }
        out.sort_unstable();
        out
    }

    /// Number of distinct nodes reachable from `e` (its DAG size).
    pub fn size(&self, e: Id) -> usize {
        self.reachable(&[e]).len()
    }

    /// The symbols `e` depends on, in ascending id order.
    pub fn free_syms(&self, e: Id) -> Vec<Id> {
        self.reachable(&[e])
            .into_iter()
            .filter(|&id| matches!(self.nodes[id.index()].op, Op::Sym(_)))
            .collect()
    }

    /// Whether `e` depends on `sym` (any node, in fact: whether `sym` occurs in `e`).
    pub fn depends_on(&self, e: Id, sym: Id) -> bool {
        if sym > e || e.index() >= self.nodes.len() {
            return false;
        }
        let base = sym.index();
        let mut seen = vec![false; e.index() + 1 - base];
        let mut stack = vec![e];
        while let Some(id) = stack.pop() {
            if id == sym {
                return true;
            }
            for &c in self.nodes[id.index()].children() {
                // Children have smaller ids; below `sym` nothing can contain it.
                if c >= sym && !seen[c.index() - base] {
                    seen[c.index() - base] = true;
                    stack.push(c);
                }
            }
        }
        false
    }

    /// DAG cost of `e` (each shared node counted once): the work generated code does.
    pub fn dag_cost(&self, e: Id) -> u64 {
        self.reachable(&[e])
            .into_iter()
            .map(|id| ops::cost(self.nodes[id.index()].op))
            .fold(0u64, u64::saturating_add)
    }

    /// Tree cost of `e` (shared nodes counted at every use).
    pub fn tree_cost(&self, e: Id) -> u64 {
        self.cost[e.index()]
    }
}
