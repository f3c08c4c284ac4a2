//! Pass/fail criteria over a vessel's metrics: boolean expressions such as
//! `overshoot_deg < 10.0 and settling_s <= 300` with `and`, `or`, `not`, comparisons
//! (`<`, `<=`, `>`, `>=`, `==`, `!=`), arithmetic (`+ - * /`, unary minus), `abs(x)` and
//! parentheses, over metric names and numbers. A comparison with a NaN metric (a window with no
//! sample, a threshold never crossed) is false.

use std::collections::BTreeMap;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f64),
    /// A metric by name.
    Var(String),
    /// −a.
    Neg(Box<Expr>),
    /// |a|.
    Abs(Box<Expr>),
    /// a op b (arithmetic).
    Arith(char, Box<Expr>, Box<Expr>),
    /// a op b (comparison).
    Cmp(&'static str, Box<Expr>, Box<Expr>),
    /// a and b.
    And(Box<Expr>, Box<Expr>),
    /// a or b.
    Or(Box<Expr>, Box<Expr>),
    /// not a.
    Not(Box<Expr>),
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Id(String),
    Op(&'static str),
    LParen,
    RParen,
}

fn lex(src: &str) -> Result<Vec<(Tok, usize)>, String> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == '.' && i + 1 < b.len() && (b[i + 1] as char).is_ascii_digit()) {
            let start = i;
            while i < b.len() && ((b[i] as char).is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                i += 1;
                if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                    i += 1;
                }
                while i < b.len() && (b[i] as char).is_ascii_digit() {
                    i += 1;
                }
            }
            let t = &src[start..i];
            out.push((Tok::Num(t.parse().map_err(|_| format!("'{t}' at {start} is not a number"))?), start));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < b.len() && ((b[i] as char).is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
            out.push((Tok::Id(src[start..i].to_string()), start));
        } else {
            let two = src.get(i..i + 2).unwrap_or("");
            let op: &'static str = match (two, c) {
                ("<=", _) => "<=",
                (">=", _) => ">=",
                ("==", _) => "==",
                ("!=", _) => "!=",
                (_, '<') => "<",
                (_, '>') => ">",
                (_, '+') => "+",
                (_, '-') => "-",
                (_, '*') => "*",
                (_, '/') => "/",
                (_, '(') => {
                    out.push((Tok::LParen, i));
                    i += 1;
                    continue;
                }
                (_, ')') => {
                    out.push((Tok::RParen, i));
                    i += 1;
                    continue;
                }
                _ => return Err(format!("unexpected '{c}' at {i}")),
            };
            out.push((Tok::Op(op), i));
            i += op.len();
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    len: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.0)
    }
    fn at(&self) -> usize {
        self.toks.get(self.pos).map(|t| t.1).unwrap_or(self.len)
    }
    fn word(&mut self, w: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Id(s)) if s == w) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn or(&mut self) -> Result<Expr, String> {
        let mut a = self.and()?;
        while self.word("or") {
            a = Expr::Or(Box::new(a), Box::new(self.and()?));
        }
        Ok(a)
    }
    fn and(&mut self) -> Result<Expr, String> {
        let mut a = self.not()?;
        while self.word("and") {
            a = Expr::And(Box::new(a), Box::new(self.not()?));
        }
        Ok(a)
    }
    fn not(&mut self) -> Result<Expr, String> {
        if self.word("not") {
            return Ok(Expr::Not(Box::new(self.not()?)));
        }
        self.cmp()
    }
    fn cmp(&mut self) -> Result<Expr, String> {
        let a = self.sum()?;
        if let Some(Tok::Op(op)) = self.peek().cloned() {
            if ["<", "<=", ">", ">=", "==", "!="].contains(&op) {
                self.pos += 1;
                return Ok(Expr::Cmp(op, Box::new(a), Box::new(self.sum()?)));
            }
        }
        Ok(a)
    }
    fn sum(&mut self) -> Result<Expr, String> {
        let mut a = self.term()?;
        while let Some(Tok::Op(op @ ("+" | "-"))) = self.peek().cloned() {
            self.pos += 1;
            a = Expr::Arith(op.chars().next().unwrap_or('+'), Box::new(a), Box::new(self.term()?));
        }
        Ok(a)
    }
    fn term(&mut self) -> Result<Expr, String> {
        let mut a = self.factor()?;
        while let Some(Tok::Op(op @ ("*" | "/"))) = self.peek().cloned() {
            self.pos += 1;
            a = Expr::Arith(op.chars().next().unwrap_or('*'), Box::new(a), Box::new(self.factor()?));
        }
        Ok(a)
    }
    fn factor(&mut self) -> Result<Expr, String> {
        let at = self.at();
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(Expr::Num(v))
            }
            Some(Tok::Op("-")) => {
                self.pos += 1;
                Ok(Expr::Neg(Box::new(self.factor()?)))
            }
            Some(Tok::LParen) => {
                self.pos += 1;
                let e = self.or()?;
                match self.peek() {
                    Some(Tok::RParen) => {
                        self.pos += 1;
                        Ok(e)
                    }
                    _ => Err(format!("expected ')' at {}", self.at())),
                }
            }
            Some(Tok::Id(name)) if name == "abs" => {
                self.pos += 1;
                if self.peek() != Some(&Tok::LParen) {
                    return Err(format!("expected '(' after abs at {}", self.at()));
                }
                Ok(Expr::Abs(Box::new(self.factor()?)))
            }
            Some(Tok::Id(name)) if !["and", "or", "not"].contains(&name.as_str()) => {
                self.pos += 1;
                Ok(Expr::Var(name))
            }
            _ => Err(format!("expected a number, a metric or '(' at {at}")),
        }
    }
}

impl Expr {
    /// Parse `src`; errors say what was expected where.
    pub fn parse(src: &str) -> Result<Expr, String> {
        let toks = lex(src)?;
        let mut p = Parser { toks, pos: 0, len: src.len() };
        let e = p.or()?;
        if p.pos != p.toks.len() {
            return Err(format!("unexpected text at {}", p.at()));
        }
        Ok(e)
    }

    /// Every metric name the expression reads.
    pub fn names(&self, out: &mut Vec<String>) {
        match self {
            Expr::Num(_) => {}
            Expr::Var(n) => out.push(n.clone()),
            Expr::Neg(a) | Expr::Abs(a) | Expr::Not(a) => a.names(out),
            Expr::Arith(_, a, b) | Expr::Cmp(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) => {
                a.names(out);
                b.names(out);
            }
        }
    }

    /// The value (a comparison or logical operator gives 1 or 0; NaN compares false).
    pub fn eval(&self, vars: &BTreeMap<&str, f64>) -> f64 {
        let b = |x: bool| if x { 1.0 } else { 0.0 };
        let truth = |x: f64| x != 0.0 && !x.is_nan();
        match self {
            Expr::Num(v) => *v,
            Expr::Var(n) => vars.get(n.as_str()).copied().unwrap_or(f64::NAN),
            Expr::Neg(a) => -a.eval(vars),
            Expr::Abs(a) => a.eval(vars).abs(),
            Expr::Arith(op, a, c) => {
                let (x, y) = (a.eval(vars), c.eval(vars));
                match op {
                    '+' => x + y,
                    '-' => x - y,
                    '*' => x * y,
                    _ => x / y,
                }
            }
            Expr::Cmp(op, a, c) => {
                let (x, y) = (a.eval(vars), c.eval(vars));
                b(match *op {
                    "<" => x < y,
                    "<=" => x <= y,
                    ">" => x > y,
                    ">=" => x >= y,
                    "==" => x == y,
                    _ => x != y && !x.is_nan() && !y.is_nan(),
                })
            }
            Expr::And(a, c) => b(truth(a.eval(vars)) && truth(c.eval(vars))),
            Expr::Or(a, c) => b(truth(a.eval(vars)) || truth(c.eval(vars))),
            Expr::Not(a) => b(!truth(a.eval(vars))),
        }
    }

    /// True if the expression holds.
    pub fn holds(&self, vars: &BTreeMap<&str, f64>) -> bool {
        let v = self.eval(vars);
        v != 0.0 && !v.is_nan()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn criteria_parse_and_evaluate() {
        let vars: BTreeMap<&str, f64> =
            [("overshoot_deg", 8.0), ("settling_s", 320.0), ("nan_metric", f64::NAN)].into();
        let t = |s: &str| Expr::parse(s).unwrap().holds(&vars);
        assert!(t("overshoot_deg < 10.0"));
        assert!(!t("overshoot_deg < 10.0 and settling_s <= 300"));
        assert!(t("overshoot_deg < 10.0 and (settling_s <= 300 or not overshoot_deg > 9)"));
        assert!(t("abs(-overshoot_deg) == 8 and 2 * overshoot_deg - 1e1 >= 6"));
        assert!(!t("nan_metric < 1") && !t("nan_metric >= 1") && !t("nan_metric != 1"));
        let mut names = Vec::new();
        Expr::parse("a < 1 or abs(b.c) > d").unwrap().names(&mut names);
        assert_eq!(names, ["a", "b.c", "d"]);
        for (bad, why) in [
            ("overshoot_deg <", "expected a number"),
            ("(a < 1", "expected ')'"),
            ("a # 1", "unexpected '#'"),
            ("a < 1 b", "unexpected text"),
        ] {
            let e = Expr::parse(bad).unwrap_err();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }
}
