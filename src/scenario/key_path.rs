//! The key path of a position in TOML text, for errors the TOML parser reports by position
//! only: `fleet[0].controller.omega_n`, not `-`.

use std::collections::HashMap;

/// One open level of the value being scanned: an inline table (its current key) or an array
/// (its current index).
enum Frame {
    Table(Option<String>),
    Array(usize),
}

/// The table header in force at each `[...]`/`[[...]]` line: `[[fleet]]` → `fleet[k]`, and a
/// sub-table `[fleet.controller]` of the k-th fleet → `fleet[k].controller`.
fn header_path(name: &str, array: bool, counts: &mut HashMap<String, usize>) -> String {
    let name = name.trim();
    // index the array-of-tables prefixes (`fleet` in `fleet.controller`)
    let mut path = String::new();
    let mut prefix = String::new();
    let parts: Vec<&str> = name.split('.').map(str::trim).collect();
    for (i, p) in parts.iter().enumerate() {
        if !prefix.is_empty() {
            prefix.push('.');
        }
        prefix.push_str(p);
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(p.trim_matches('"'));
        let last = i + 1 == parts.len();
        if last && array {
            let k = counts.entry(prefix.clone()).or_insert(0);
            *k += 1;
            path.push_str(&format!("[{}]", *k - 1));
            // a new element: its own nested arrays count afresh
            let own = format!("{prefix}.");
            counts.retain(|n, _| !n.starts_with(&own));
        } else if let Some(k) = counts.get(&prefix) {
            path.push_str(&format!("[{}]", k.saturating_sub(1)));
        }
    }
    path
}

/// The dotted key path of the value at byte `offset` of `src` (None: before any key).
pub(super) fn key_at(src: &str, offset: usize) -> Option<String> {
    let mut offset = offset.min(src.len());
    while !src.is_char_boundary(offset) {
        offset -= 1;
    }
    let text = &src[..offset];
    // the table header in force, and where its body starts
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut header = String::new();
    let mut body = 0;
    let mut pos = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let complete = line.ends_with('\n');
        if complete {
            if let Some(rest) = t.strip_prefix("[[") {
                if let Some(end) = rest.find("]]") {
                    header = header_path(&rest[..end], true, &mut counts);
                    body = pos + line.len();
                }
            } else if let Some(rest) = t.strip_prefix('[') {
                if let Some(end) = rest.find(']') {
                    header = header_path(&rest[..end], false, &mut counts);
                    body = pos + line.len();
                }
            }
        }
        pos += line.len();
    }
    // scan the table's body up to the offset: keys, inline tables and arrays
    let mut stack = vec![Frame::Table(None)];
    let mut word = String::new();
    let mut in_word = false;
    let mut chars = text[body..].chars().peekable();
    while let Some(c) = chars.next() {
        let ident = c.is_alphanumeric() || c == '_' || c == '-' || c == '.';
        if ident && !in_word {
            word.clear();
        }
        in_word = ident;
        match c {
            '"' | '\'' => {
                // a quoted key or a string value
                let mut s = String::new();
                while let Some(d) = chars.next() {
                    if d == '\\' && c == '"' {
                        chars.next();
                        continue;
                    }
                    if d == c {
                        break;
                    }
                    s.push(d);
                }
                word = s;
            }
            '#' => {
                for d in chars.by_ref() {
                    if d == '\n' {
                        break;
                    }
                }
                if stack.len() == 1 {
                    stack[0] = Frame::Table(None);
                }
            }
            '=' => {
                if let Some(Frame::Table(k)) = stack.last_mut() {
                    *k = Some(std::mem::take(&mut word));
                }
            }
            '{' => stack.push(Frame::Table(None)),
            '[' => stack.push(Frame::Array(0)),
            '}' | ']' if stack.len() > 1 => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Frame::Array(i)) => *i += 1,
                Some(Frame::Table(k)) => *k = None,
                None => {}
            },
            '\n' if stack.len() == 1 => stack[0] = Frame::Table(None),
            c if ident => word.push(c),
            _ => {}
        }
    }
    let mut path = header;
    for f in &stack {
        match f {
            Frame::Table(Some(k)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Array(i) => path.push_str(&format!("[{i}]")),
            Frame::Table(None) => {}
        }
    }
    (!path.is_empty()).then_some(path)
}

#[cfg(test)]
mod tests {
    use super::key_at;

    fn at(src: &str, needle: &str) -> Option<String> {
        key_at(src, src.find(needle).unwrap())
    }

    #[test]
    fn paths_through_tables_arrays_and_inline_tables() {
        let src = "[simulation]\ndt = \"x\"\n[[fleet]]\nvessel = \"a\"\n[[fleet]]\nvessel = \"b\"\n\
                   controller = { type = \"heading_pid\", omega_n = true }\n\
                   disturbances = [ { type = \"current\" }, { type = \"waves\", hs = \"big\" } ]\n\
                   [fleet.params]\nNr = [1, 2, \"z\"]\n[record]\nevery = -1\n";
        assert_eq!(at(src, "\"x\"").as_deref(), Some("simulation.dt"));
        assert_eq!(at(src, "true").as_deref(), Some("fleet[1].controller.omega_n"));
        assert_eq!(at(src, "\"big\"").as_deref(), Some("fleet[1].disturbances[1].hs"));
        assert_eq!(at(src, "\"z\"").as_deref(), Some("fleet[1].params.Nr[2]"));
        assert_eq!(at(src, "-1").as_deref(), Some("record.every"));
        assert_eq!(key_at(src, 0), None);
    }
}
