//! Test helpers: a tiny infix parser into an `Arena` (`x^2 - 2*sin(y)`, `ln x`, `d/dx ...`).
#![allow(dead_code)]

use smc_dsl::sym::{Arena, Func, Id};

struct P<'a> {
    ar: &'a mut Arena,
    toks: Vec<String>,
    pos: usize,
}

fn lex(s: &str) -> Vec<String> {
    let cs: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let st = i;
            while i < cs.len()
                && (cs[i].is_ascii_digit()
                    || cs[i] == '.'
                    || cs[i] == 'e'
                    || ((cs[i] == '-' || cs[i] == '+') && cs[i - 1] == 'e'))
            {
                i += 1;
            }
            out.push(cs[st..i].iter().collect());
        } else if c.is_alphabetic() || c == '_' {
            let st = i;
            while i < cs.len() && (cs[i].is_alphanumeric() || cs[i] == '_') {
                i += 1;
            }
            out.push(cs[st..i].iter().collect());
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

impl P<'_> {
    fn peek(&self) -> Option<&str> {
        self.toks.get(self.pos).map(|s| s.as_str())
    }
    fn eat(&mut self, t: &str) -> bool {
        if self.peek() == Some(t) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expr(&mut self) -> Id {
        let mut a = self.term();
        loop {
            if self.eat("+") {
                let b = self.term();
                a = self.ar.add(a, b);
            } else if self.eat("-") {
                let b = self.term();
                a = self.ar.sub(a, b);
            } else {
                return a;
            }
        }
    }
    fn term(&mut self) -> Id {
        let mut a = self.unary();
        loop {
            if self.eat("*") {
                let b = self.unary();
                a = self.ar.mul(a, b);
            } else if self.eat("/") {
                let b = self.unary();
                a = self.ar.div(a, b);
            } else {
                return a;
            }
        }
    }
    fn unary(&mut self) -> Id {
        if self.eat("-") {
            let a = self.unary();
            self.ar.neg(a)
        } else {
            self.power()
        }
    }
    fn power(&mut self) -> Id {
        let b = self.atom();
        if self.eat("^") {
            let e = self.unary();
            self.ar.pow(b, e)
        } else {
            b
        }
    }
    fn atom(&mut self) -> Id {
        let t = self.peek().expect("unexpected end").to_owned();
        self.pos += 1;
        if t == "(" {
            let e = self.expr();
            assert!(self.eat(")"), "expected )");
            return e;
        }
        if let Ok(v) = t.parse::<f64>() {
            return self.ar.num(v);
        }
        let func = if t == "step" {
            Some((Func::Step, 1))
        } else {
            Arena::func_by_name(&t)
        };
        if let Some((f, _)) = func {
            let args = if self.eat("(") {
                let mut args = vec![self.expr()];
                while self.eat(",") {
                    args.push(self.expr());
                }
                assert!(self.eat(")"), "expected )");
                args
            } else {
                vec![self.power()]
            };
            return self.ar.call(f, &args).expect("arity");
        }
        self.ar.sym(&t)
    }
}

/// Parses `src` into `ar`; `d/dx e` differentiates.
pub fn parse(ar: &mut Arena, src: &str) -> Id {
    let src = src.trim();
    if let Some(rest) = src.strip_prefix("d/d") {
        let var: String = rest.chars().take_while(|c| c.is_alphanumeric()).collect();
        let body = &rest[var.len()..];
        let e = parse(ar, body);
        let x = ar.sym(&var);
        return ar.diff(e, x).expect("diff");
    }
    let toks = lex(src);
    let mut p = P { ar, toks, pos: 0 };
    let e = p.expr();
    assert!(p.pos == p.toks.len(), "trailing input in {src:?}");
    e
}

/// Asserts that `lhs` and `rhs` parse to the same node (canonical forms are unique).
pub fn same(lhs: &str, rhs: &str) {
    let mut ar = Arena::new();
    let a = parse(&mut ar, lhs);
    let b = parse(&mut ar, rhs);
    assert_eq!(
        a,
        b,
        "{lhs:?} gave `{}`, expected `{}`",
        ar.display(a),
        ar.display(b)
    );
}

/// Asserts that `src` (after simplification) displays as `shown`.
pub fn shows(src: &str, shown: &str) {
    let mut ar = Arena::new();
    let a = parse(&mut ar, src);
    let (s, _) = ar.simplify(a).expect("simplify");
    assert_eq!(ar.display(s), shown, "for {src:?}");
}

/// A deterministic xorshift generator for sampling points.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}
