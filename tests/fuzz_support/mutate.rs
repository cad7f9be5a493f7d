//! Input generators: structure-aware mutations of a valid file, and arbitrary bytes.
//!
//! Every generated input is at most [`MAX_LEN`] bytes, so a parser that is linear in its input
//! answers each one quickly; a slow answer is reported as a hang by the runner.

use proptest::prelude::*;

/// Largest generated input, bytes.
pub const MAX_LEN: usize = 64 * 1024;

/// Cell and value replacements: the spellings that break naive number parsing, the edges of
/// each documented range, and text that breaks CSV or TOML structure.
pub fn tokens() -> Vec<Vec<u8>> {
    let mut t: Vec<Vec<u8>> = [
        "NaN",
        "nan",
        "-nan",
        "+nan",
        "inf",
        "-inf",
        "+inf",
        "infinity",
        "-Infinity",
        "INF",
        "-0",
        "-0.0",
        "+0",
        "0",
        "0.0",
        "1e309",
        "-1e309",
        "1e999",
        "1e-400",
        "1e308",
        "9e307",
        "1.7976931348623157e308",
        "1.8e308",
        "5e-324",
        "1e-320",
        "2.5e-323",
        "1e-310",
        "2.2250738585072014e-308",
        "-1",
        "-1e-300",
        "1e-6",
        "1e-7",
        "0.5",
        "1",
        "1.0",
        "1.5",
        "3",
        "10",
        "40",
        "40.0000001",
        "100",
        "100.0",
        "100.0000001",
        "99.99999999999999",
        "250",
        "250.0000001",
        "100000",
        "100001",
        "10000",
        "10001",
        "2147483647",
        "4294967296",
        "9223372036854775807",
        "-9223372036854775808",
        "18446744073709551616",
        "1_000",
        "0x10",
        "1,5",
        "1.2.3",
        "--1",
        "+-1",
        "1e",
        "1e+",
        ".",
        "+.5",
        "5.",
        "e5",
        "½",
        "١٢",
        "１２",
        "",
        " ",
        "\t",
        "\"\"",
        "\"",
        "\"a,b\"",
        "\"x\ny\"",
        "'",
        "'''",
        "\"\"\"",
        "\u{feff}",
        "\0",
        "\r",
        "\r\n",
        "\n",
        ",",
        ",,",
        "|",
        "traction",
        "fan|hydraulic",
        "traction|traction",
        "air+liquid",
        "liquid",
        "true",
        "false",
        "[]",
        "[1.0]",
        "[nan]",
        "[-1.0, inf]",
        "{}",
        "{ a = 1 }",
        "[[a]]",
        "[vehicle]",
        "[fan.rating]",
        "[simulation.road]",
        "profile_csv = \"\"",
        "=",
        "#",
        "x = 1",
        "1979-05-27T07:32:00Z",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    t.push(vec![0xff]);
    t.push(vec![0xc3, 0x28]);
    t.push(vec![0xed, 0xa0, 0x80]); // an encoded surrogate: not UTF-8
    t.push(vec![0xef, 0xbb]); // a truncated BOM
    t.push(vec![b'9'; 400]);
    t.push(format!("1{}", "0".repeat(400)).into_bytes());
    t.push(format!("0.{}1", "0".repeat(1000)).into_bytes());
    t.push(format!("1e{}", "9".repeat(30)).into_bytes());
    t.push(format!("-1e-{}", "9".repeat(30)).into_bytes());
    t.push(vec![b'x'; 5000]);
    t.push(format!("\"{}\"", "y,".repeat(2000)).into_bytes());
    t.push(b",".repeat(300));
    t
}

/// One edit of an input. Positions and indices are taken modulo what exists.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// Flip one bit of one byte.
    FlipBit(usize, u8),
    /// Insert one byte.
    InsertByte(usize, u8),
    /// Delete up to `len` bytes.
    DeleteBytes(usize, usize),
    /// Insert a token at a byte position.
    InsertToken(usize, usize),
    /// Replace the n-th number of the text with a token.
    ReplaceNumber(usize, usize),
    /// Replace cell `c` of line `l` (cells split at `,`) with a token.
    SetCell(usize, usize, usize),
    /// Replace what follows the first `=` of line `l` with a token.
    SetValue(usize, usize),
    /// Repeat line `l` `n` more times.
    DuplicateLine(usize, usize),
    /// Delete line `l`.
    DeleteLine(usize),
    /// Swap two lines.
    SwapLines(usize, usize),
    /// Swap two cells of one line.
    SwapCells(usize, usize, usize),
    /// Keep only the first ‰ of the input.
    Truncate(u16),
    /// Turn every `\n` into `\r\n`.
    Crlf,
    /// Put a UTF-8 byte-order mark in front.
    Bom,
}

/// A mutation, weighted towards the structure-aware ones.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    let ntok = tokens().len();
    prop_oneof![
        2 => (any::<usize>(), 0u8..8).prop_map(|(a, b)| Mutation::FlipBit(a, b)),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Mutation::InsertByte(a, b)),
        2 => (any::<usize>(), 1usize..64).prop_map(|(a, n)| Mutation::DeleteBytes(a, n)),
        2 => (any::<usize>(), 0..ntok).prop_map(|(a, t)| Mutation::InsertToken(a, t)),
        6 => (any::<usize>(), 0..ntok).prop_map(|(n, t)| Mutation::ReplaceNumber(n, t)),
        4 => (any::<usize>(), any::<usize>(), 0..ntok)
            .prop_map(|(l, c, t)| Mutation::SetCell(l, c, t)),
        4 => (any::<usize>(), 0..ntok).prop_map(|(l, t)| Mutation::SetValue(l, t)),
        2 => (any::<usize>(), prop_oneof![4 => 1usize..3, 1 => 3usize..300])
            .prop_map(|(l, n)| Mutation::DuplicateLine(l, n)),
        2 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        2 => (any::<usize>(), any::<usize>(), any::<usize>())
            .prop_map(|(l, a, b)| Mutation::SwapCells(l, a, b)),
        1 => (0u16..1000).prop_map(Mutation::Truncate),
        1 => Just(Mutation::Crlf),
        1 => Just(Mutation::Bom),
    ]
}

/// Byte ranges of the lines of `s` (without their `\n`).
fn line_ranges(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &b) in s.iter().enumerate() {
        if b == b'\n' {
            out.push((start, i));
            start = i + 1;
        }
    }
    if start < s.len() {
        out.push((start, s.len()));
    }
    out
}

/// Byte ranges of the numbers of `s`: maximal runs of `[0-9.eE+-]` holding a digit and not
/// glued to a letter or underscore before them.
fn number_ranges(s: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-');
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let glued = i > 0 && (s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
        if is_num(s[i]) && !glued {
            let start = i;
            while i < s.len() && is_num(s[i]) {
                i += 1;
            }
            if s[start..i].iter().any(u8::is_ascii_digit) {
                out.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the `,`-separated cells of `s[lo..hi]`.
fn cell_ranges(s: &[u8], lo: usize, hi: usize) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = lo;
    for (i, &b) in s.iter().enumerate().take(hi).skip(lo) {
        if b == b',' {
            out.push((start, i));
            start = i + 1;
        }
    }
    out.push((start, hi));
    out
}

fn splice(s: &mut Vec<u8>, (lo, hi): (usize, usize), with: &[u8]) {
    s.splice(lo..hi, with.iter().copied());
}

/// Applies one mutation in place.
pub fn apply(s: &mut Vec<u8>, m: &Mutation, tokens: &[Vec<u8>]) {
    let len = s.len();
    match *m {
        Mutation::FlipBit(at, bit) if len > 0 => s[at % len] ^= 1 << bit,
        Mutation::InsertByte(at, b) => s.insert(at % (len + 1), b),
        Mutation::DeleteBytes(at, n) if len > 0 => {
            let lo = at % len;
            s.drain(lo..(lo + n).min(len));
        }
        Mutation::InsertToken(at, t) => {
            let at = at % (len + 1);
            splice(s, (at, at), &tokens[t]);
        }
        Mutation::ReplaceNumber(n, t) => {
            let nums = number_ranges(s);
            if !nums.is_empty() {
                splice(s, nums[n % nums.len()], &tokens[t]);
            }
        }
        Mutation::SetCell(l, c, t) => {
            let lines = line_ranges(s);
            if !lines.is_empty() {
                let (lo, hi) = lines[l % lines.len()];
                let cells = cell_ranges(s, lo, hi);
                splice(s, cells[c % cells.len()], &tokens[t]);
            }
        }
        Mutation::SetValue(l, t) => {
            let lines = line_ranges(s);
            if !lines.is_empty() {
                let (lo, hi) = lines[l % lines.len()];
                if let Some(eq) = s[lo..hi].iter().position(|&b| b == b'=') {
                    let mut with = b" ".to_vec();
                    with.extend_from_slice(&tokens[t]);
                    splice(s, (lo + eq + 1, hi), &with);
                }
            }
        }
        Mutation::DuplicateLine(l, n) => {
            let lines = line_ranges(s);
            if !lines.is_empty() {
                let (lo, hi) = lines[l % lines.len()];
                let mut line = s[lo..hi].to_vec();
                line.push(b'\n');
                let copies: Vec<u8> = line.repeat(n);
                splice(s, (lo, lo), &copies);
            }
        }
        Mutation::DeleteLine(l) => {
            let lines = line_ranges(s);
            if !lines.is_empty() {
                let (lo, hi) = lines[l % lines.len()];
                splice(s, (lo, (hi + 1).min(len)), b"");
            }
        }
        Mutation::SwapLines(a, b) => {
            let lines = line_ranges(s);
            if lines.len() > 1 {
                let (x, y) = (lines[a % lines.len()], lines[b % lines.len()]);
                let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                if first != second {
                    let (fa, sa) = (s[first.0..first.1].to_vec(), s[second.0..second.1].to_vec());
                    splice(s, second, &fa);
                    splice(s, first, &sa);
                }
            }
        }
        Mutation::SwapCells(l, a, b) => {
            let lines = line_ranges(s);
            if !lines.is_empty() {
                let (lo, hi) = lines[l % lines.len()];
                let cells = cell_ranges(s, lo, hi);
                let (x, y) = (cells[a % cells.len()], cells[b % cells.len()]);
                let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                if first != second {
                    let (fa, sa) = (s[first.0..first.1].to_vec(), s[second.0..second.1].to_vec());
                    splice(s, second, &fa);
                    splice(s, first, &sa);
                }
            }
        }
        Mutation::Truncate(permille) => s.truncate(len * usize::from(permille) / 1000),
        Mutation::Crlf => {
            let mut out = Vec::with_capacity(len + len / 16);
            for &b in s.iter() {
                if b == b'\n' {
                    out.push(b'\r');
                }
                out.push(b);
            }
            *s = out;
        }
        Mutation::Bom => splice(s, (0, 0), "\u{feff}".as_bytes()),
        Mutation::FlipBit(..) | Mutation::DeleteBytes(..) => {}
    }
    s.truncate(MAX_LEN);
}

/// A valid seed file mutated by a few edits.
pub fn mutated(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    let tokens = tokens();
    (0..seeds.len(), proptest::collection::vec(mutation(), 1..8)).prop_map(move |(i, ms)| {
        let mut s = seeds[i].clone();
        for m in &ms {
            apply(&mut s, m, &tokens);
        }
        s
    })
}

/// Arbitrary bytes, up to 2 KiB.
pub fn arbitrary() -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(any::<u8>(), 0..2048)
}

/// A valid first line (the header) followed by bytes from the alphabet of numbers and CSV or
/// TOML structure, so that the row or value checks are reached.
pub fn after_header(header: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    const ALPHABET: &[u8] = b"0123456789.,,,,eE-+\n\n\r\"naifNI |=[]#_x ";
    proptest::collection::vec(proptest::sample::select(ALPHABET), 0..1024).prop_map(move |tail| {
        let mut s = header.clone();
        s.extend_from_slice(&tail);
        s
    })
}
