//! A TOML error as a user needs it: the line of the offending key, the key's path in the file
//! (`edge.burrs[1].seed`), the value written there and what is wrong with it; long lines cut
//! so that a 10 MB line is not echoed back.
//!
//! An error inside a table read as a whole (the scenario's `kind`-tagged tables) is pointed by
//! toml at the table's header, with the key named in the message (`in `seed``); this finds the
//! key's own line under that header.

/// Longest stretch of a line of the file quoted in a message, characters.
const QUOTE: usize = 80;

/// `e` as `line N: path = value: message` (or `line N, column C: message` where no key is
/// involved), with the offending line quoted.
pub fn describe(text: &str, e: &toml::de::Error) -> String {
    let raw = e.message().trim_end();
    // `tagged::many` prefixes an entry's message with its index.
    let (index, inner) = match raw
        .strip_prefix('[')
        .and_then(|r| r.split_once("]: "))
        .and_then(|(i, rest)| Some((i.parse::<usize>().ok()?, rest)))
    {
        Some((i, rest)) => (Some(i), rest),
        None => (None, raw),
    };
    let (message, keys) = split_keys(inner);
    // An integer beyond 64 bits fails as a type error that names no key and no range.
    let range = out_of_range(message);
    let message = range.as_deref().unwrap_or(message);
    // An unknown key is named in the message only.
    let keys = keys.or_else(|| {
        message
            .strip_prefix("unknown field `")
            .and_then(|r| r.split_once('`'))
            .map(|(k, _)| k)
    });
    let keys: Vec<String> = keys
        .map(|k| k.split('.').map(str::to_string).collect())
        .unwrap_or_default();
    let lines: Vec<&str> = text.split('\n').collect();
    let Some(span) = e.span() else {
        return message.to_string();
    };
    let at_line = text[..span.start.min(text.len())].matches('\n').count();
    let column = span.start
        - text[..span.start.min(text.len())]
            .rfind('\n')
            .map_or(0, |p| p + 1);
    // A key missing from the top level is pointed at the whole document.
    let whole = span.start == 0 && span.end >= text.trim_end().len();
    let header = lines
        .get(at_line)
        .and_then(|l| header_of(l))
        .filter(|_| !whole);
    let syntax = text.parse::<toml::Table>().is_err();
    let Some((array, table)) = header.filter(|_| !syntax) else {
        let line = lines.get(at_line).copied().unwrap_or("");
        if !syntax && message.starts_with("missing field") {
            // toml points a key missing from the top level at the file's start.
            return format!("{message} (a top-level key)");
        }
        // The span is on a key's own line, or is a syntax error.
        return match key_value(line).filter(|_| !syntax || range.is_some()) {
            Some((key, value)) => {
                let path = enclosing_table(&lines, at_line)
                    .map(|t| format!("{t}.{key}"))
                    .unwrap_or_else(|| key.to_string());
                format!("line {}: {path} = {}: {message}", at_line + 1, cut(value))
            }
            None => format!(
                "line {}, column {}: {message}\n  {} | {}",
                at_line + 1,
                column + 1,
                at_line + 1,
                cut_around(line, column)
            ),
        };
    };
    // The span is a table's header: find the entry, then the key under it.
    let mut start = at_line;
    let mut path = table.clone();
    if array {
        // The entries' headers; without an index, the entry is the one toml pointed at.
        let headers: Vec<usize> = (0..lines.len())
            .filter(|&l| header_of(lines[l]) == Some((true, table.clone())))
            .collect();
        let nth = index.unwrap_or_else(|| headers.iter().filter(|&&l| l < at_line).count());
        if let Some(&l) = headers.get(nth) {
            start = l;
        }
        path = format!("{table}[{nth}]");
    }
    match find_key(&lines, start, &table, &keys) {
        Some((line, value)) => format!(
            "line {}: {path}.{} = {}: {message}",
            line + 1,
            keys.join("."),
            cut(value)
        ),
        None if keys.is_empty() => format!("line {}: [{path}]: {message}", start + 1),
        None => format!("line {}: [{path}] {}: {message}", start + 1, keys.join(".")),
    }
}

/// The message for toml's "invalid type: integer `N` as i128" (an integer that does not fit
/// TOML's 64-bit signed integers), or `None` for any other message.
fn out_of_range(message: &str) -> Option<String> {
    let n = message
        .strip_prefix("invalid type: integer `")?
        .split_once("` as i128")?
        .0;
    Some(format!(
        "{n} is outside TOML's integers, {} … {} (64-bit signed)",
        i64::MIN,
        i64::MAX
    ))
}

/// (message, keys) from toml's `message\nin `a.b`` form.
fn split_keys(text: &str) -> (&str, Option<&str>) {
    match text.rsplit_once("\nin `") {
        Some((m, k)) => (m, Some(k.trim_end_matches('`'))),
        None => (text, None),
    }
}

/// `(is_array, name)` of a `[name]` or `[[name]]` line.
fn header_of(line: &str) -> Option<(bool, String)> {
    let l = strip_comment(line).trim();
    if let Some(inner) = l.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
        return Some((true, normalise(inner)));
    }
    let inner = l.strip_prefix('[')?.strip_suffix(']')?;
    Some((false, normalise(inner)))
}

fn normalise(name: &str) -> String {
    name.split('.')
        .map(|p| p.trim().trim_matches('"'))
        .collect::<Vec<_>>()
        .join(".")
}

/// `(key, value)` of a `key = value` line, the comment dropped.
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = strip_comment(line).split_once('=')?;
    let k = k.trim().trim_matches('"');
    (!k.is_empty() && !k.starts_with('[')).then_some((k, v.trim()))
}

/// The line before its `#` comment (a `#` inside a quoted string is kept).
fn strip_comment(line: &str) -> &str {
    let mut quoted = false;
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return &line[..i],
            _ => {}
        }
    }
    line
}

/// The table whose header is the last one at or above `line`.
fn enclosing_table(lines: &[&str], line: usize) -> Option<String> {
    let last = line.min(lines.len().saturating_sub(1));
    let (at, (array, table)) = (0..=last)
        .rev()
        .find_map(|l| header_of(lines[l]).map(|h| (l, h)))?;
    if !array {
        return Some(table);
    }
    // An entry of an array of tables: its index among the entries before it.
    let nth = (0..at)
        .filter(|&l| header_of(lines[l]) == Some((true, table.clone())))
        .count();
    Some(format!("{table}[{nth}]"))
}

/// The line and value of `keys` under the header at `start` (`table`): the last key in the
/// table itself, or in a sub-table `[table.k1…]` that follows.
fn find_key<'a>(
    lines: &[&'a str],
    start: usize,
    table: &str,
    keys: &[String],
) -> Option<(usize, &'a str)> {
    let (last, parents) = keys.split_last()?;
    let sub = std::iter::once(table.to_string())
        .chain(parents.iter().cloned())
        .collect::<Vec<_>>()
        .join(".");
    // The body to search: the header's own, or that of `[sub]` if the key is in a sub-table.
    let from = if parents.is_empty() {
        start
    } else {
        (start..lines.len()).find(|&l| header_of(lines[l]).is_some_and(|(_, t)| t == sub))?
    };
    lines
        .iter()
        .enumerate()
        .skip(from + 1)
        .take_while(|(_, line)| header_of(line).is_none())
        .find_map(|(l, line)| {
            key_value(line)
                .filter(|(k, _)| *k == last)
                .map(|(_, v)| (l, v))
        })
}

/// At most [`QUOTE`] characters of `s`, with `…` where it was cut.
fn cut(s: &str) -> String {
    if s.chars().count() <= QUOTE {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(QUOTE).collect::<String>())
    }
}

/// At most [`QUOTE`] characters of `line` around byte `column`, with `…` where it was cut.
fn cut_around(line: &str, column: usize) -> String {
    let at = line[..column.min(line.len())].chars().count();
    let first = at.saturating_sub(QUOTE / 2);
    let body: String = line.chars().skip(first).take(QUOTE).collect();
    let more = line.chars().count() > first + QUOTE;
    format!(
        "{}{body}{}",
        if first > 0 { "…" } else { "" },
        if more { "…" } else { "" }
    )
}
