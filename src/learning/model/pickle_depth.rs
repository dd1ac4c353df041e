//! A bound on a PyTorch checkpoint's pickle before candle reads it: candle's reader builds nested
//! objects recursively, so a pickle that nests lists a hundred thousand deep overflows the stack.
//! This walks the opcodes candle understands and reports the tallest the pickle's stack grows
//! (a nested structure is pushed whole before it is closed, so the height bounds the nesting).

use std::io::Read;
use std::path::Path;

/// Tallest pickle stack accepted. A homework state_dict needs a few hundred at most (Python writes
/// dict items in batches of 1000).
pub const MAX_PICKLE_STACK: usize = 20_000;

/// The tallest stack of every `data.pkl` in the zip at `path`, or None when the file is not a zip
/// with a pickle in it (candle then says what is wrong) or the pickle uses an opcode candle cannot
/// read either.
pub fn tallest_pickle_stack(path: &Path) -> Option<usize> {
    let file = std::fs::File::open(path).ok()?;
    let mut zip = zip::ZipArchive::new(std::io::BufReader::new(file)).ok()?;
    let names: Vec<String> = zip
        .file_names()
        .filter_map(|n| n.ok().map(|n| n.into_owned()))
        .collect();
    let mut tallest = None;
    for name in names.iter().filter(|n| n.ends_with("data.pkl")) {
        let mut bytes = Vec::new();
        // A pickle is small; a zip entry claiming gigabytes is cut off at 256 MB.
        zip.by_name(name)
            .ok()?
            .take(256 << 20)
            .read_to_end(&mut bytes)
            .ok()?;
        let height = stack_height(&bytes)?;
        tallest = Some(tallest.unwrap_or(0).max(height));
    }
    tallest
}

/// The tallest the stack grows while running `pickle` (marks count as entries); None on an opcode
/// outside candle's set or a truncated argument.
fn stack_height(pickle: &[u8]) -> Option<usize> {
    let (mut i, mut height, mut tallest) = (0usize, 0usize, 0usize);
    let mut marks: Vec<usize> = Vec::new();
    let arg = |i: usize, n: usize| (i + n <= pickle.len()).then_some(i + n);
    let le32 = |i: usize| -> Option<usize> {
        let b = pickle.get(i..i + 4)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    while i < pickle.len() {
        let op = pickle[i];
        i += 1;
        // (bytes of argument, entries popped, entries pushed)
        let (next, pop, push) = match op {
            0x80 | b'q' | b'K' | b'h' => (arg(i, 1)?, 0, usize::from(op == b'K' || op == b'h')),
            b'r' => (arg(i, 4)?, 0, 0),
            b'j' | b'J' => (arg(i, 4)?, 0, 1),
            b'M' => (arg(i, 2)?, 0, 1),
            b'G' => (arg(i, 8)?, 0, 1),
            b'X' => (arg(i + 4, le32(i)?)?, 0, 1),
            0x8a => (arg(i + 1, *pickle.get(i)? as usize)?, 0, 1),
            b'c' => {
                let first = pickle[i..].iter().position(|&b| b == b'\n')? + i + 1;
                let second = pickle[first..].iter().position(|&b| b == b'\n')? + first + 1;
                (second, 0, 1)
            }
            b')' | 0x88 | 0x89 | b'N' | b'}' | b'd' | b']' => (i, 0, 1),
            b'Q' | 0x85 => (i, 1, 1),
            0x86 => (i, 2, 1),
            0x87 => (i, 3, 1),
            b'R' | b'b' | 0x81 => (i, 2, 1),
            b's' => (i, 2, 0),
            b'a' => (i, 1, 0),
            b'(' => {
                marks.push(height);
                (i, 0, 1)
            }
            // Pop to the mark (the mark included); a tuple pushes its result.
            b't' | b'u' | b'e' => {
                let mark = marks.pop()?;
                (i, height - mark, usize::from(op == b't'))
            }
            b'.' => return Some(tallest),
            _ => return None,
        };
        height = height.checked_sub(pop)? + push;
        tallest = tallest.max(height);
        i = next;
    }
    Some(tallest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_lists_grow_the_stack_by_their_depth() {
        // What Python writes for [[[]]] (protocol 2): PROTO 2, EMPTY_LIST, BINPUT 0, EMPTY_LIST,
        // BINPUT 1, EMPTY_LIST, BINPUT 2, APPEND, APPEND, STOP.
        let three = [
            0x80, 2, b']', b'q', 0, b']', b'q', 1, b']', b'q', 2, b'a', b'a', b'.',
        ];
        assert_eq!(stack_height(&three), Some(3));
        let mut deep = vec![0x80, 2];
        for k in 0..1000u32 {
            deep.extend([b']', b'r']);
            deep.extend(k.to_le_bytes());
        }
        deep.extend(std::iter::repeat_n(b'a', 999));
        deep.push(b'.');
        assert_eq!(stack_height(&deep), Some(1000));
    }

    #[test]
    fn a_dict_batch_counts_its_mark_and_items_and_unknown_opcodes_give_up() {
        // {"a": 1}: EMPTY_DICT, MARK, BINUNICODE "a", BININT1 1, SETITEMS, STOP.
        let dict = [b'}', b'(', b'X', 1, 0, 0, 0, b'a', b'K', 1, b'u', b'.'];
        assert_eq!(stack_height(&dict), Some(4));
        assert_eq!(stack_height(&[b'}', 0xff]), None);
        assert_eq!(stack_height(&[b'X', 9, 0, 0, 0, b'a']), None);
    }
}
