//! The URDF's XML before urdf-rs reads it: the limits a hostile file could break (nesting,
//! node count, link and joint counts), a `<robot>` root, the line of every link and joint for
//! the errors, and warnings for the elements urdf-rs ignores silently.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{Error, Result};
use crate::file::{MAX_JOINTS, MAX_LINKS, MAX_XML_DEPTH, MAX_XML_NODES};

/// Parses `text` (from `source`) with the limits on, and makes the checks urdf-rs does not.
pub(super) fn check(text: &str, source: &Path) -> Result<Prechecked> {
    // roxmltree first: its errors carry line and column, urdf-rs's often do not, and the
    // limits are checked on its tree before urdf-rs runs.
    // roxmltree's tokenizer recurses into nested elements too: bound the nesting first.
    check_nesting(text, source)?;
    let opts = roxmltree::ParsingOptions {
        nodes_limit: MAX_XML_NODES,
        ..roxmltree::ParsingOptions::default()
    };
    match roxmltree::Document::parse_with_options(text, opts) {
        Ok(doc) => precheck(&doc, source),
        Err(roxmltree::Error::NodesLimitReached) => Err(Error::TooMany {
            path: source.to_path_buf(),
            what: "XML nodes",
            limit: MAX_XML_NODES as usize,
        }),
        Err(e) => {
            let pos = e.pos();
            let mut message = e.to_string();
            if !message.contains(&format!("{}:{}", pos.row, pos.col)) {
                message = format!("{message} at {}:{}", pos.row, pos.col);
            }
            Err(Error::Xml {
                path: source.to_path_buf(),
                message,
            })
        }
    }
}

/// The checks on the parsed XML that urdf-rs does not make: a `<robot>` root, link and joint
/// counts. Returns the line of every link and joint (`link "name"` → line) for the errors, and
/// a warning for every unknown element under `<robot>`, `<link>` or `<joint>` (urdf-rs ignores
/// them silently).
fn precheck(doc: &roxmltree::Document<'_>, source: &Path) -> Result<Prechecked> {
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(Error::NotARobot {
            path: source.to_path_buf(),
            line: doc.text_pos_at(root.range().start).row,
            found: root.tag_name().name().to_string(),
        });
    }
    let (mut links, mut joints) = (0usize, 0usize);
    let mut lines = HashMap::new();
    let mut warnings = Vec::new();
    // Lines counted incrementally (elements visited in document order): linear, where
    // `text_pos_at` per element would rescan the text from its start.
    let text = doc.input_text().as_bytes();
    let (mut at, mut line) = (0usize, 1u32);
    let mut line_of = |n: roxmltree::Node<'_, '_>| -> u32 {
        let start = n.range().start;
        let newlines = text.get(at..start).map_or(0, bytecount_newlines);
        line = line.saturating_add(u32::try_from(newlines).unwrap_or(u32::MAX));
        at = start.max(at);
        line
    };
    for child in root.children().filter(roxmltree::Node::is_element) {
        let kind = child.tag_name().name();
        let known: &[&str] = match kind {
            "link" => {
                links += 1;
                &["inertial", "visual", "collision"]
            }
            "joint" => {
                joints += 1;
                &[
                    "origin",
                    "parent",
                    "child",
                    "axis",
                    "calibration",
                    "dynamics",
                    "limit",
                    "mimic",
                    "safety_controller",
                ]
            }
            "material" | "transmission" | "gazebo" | "ros2_control" => continue,
            other => {
                let l = line_of(child);
                warnings.push(format!(
                    "line {l}: unknown element `<{other}>` in `<robot>` (ignored)"
                ));
                continue;
            }
        };
        let l = line_of(child);
        let el = match child.attribute("name") {
            Some(name) => {
                let el = format!("{kind} \"{name}\"");
                lines.entry(el.clone()).or_insert(l);
                el
            }
            None => kind.to_string(),
        };
        for g in child.children().filter(roxmltree::Node::is_element) {
            let name = g.tag_name().name();
            if !known.contains(&name) {
                let l = line_of(g);
                warnings.push(format!(
                    "line {l}: {el}: unknown element `<{name}>` (ignored; a misspelling?)"
                ));
            }
        }
    }
    for (what, n, limit) in [("links", links, MAX_LINKS), ("joints", joints, MAX_JOINTS)] {
        if n > limit {
            return Err(Error::TooMany {
                path: source.to_path_buf(),
                what,
                limit,
            });
        }
    }
    Ok(Prechecked { lines, warnings })
}

/// What [`precheck`] found: the line of every link and joint, and warnings.
pub(super) struct Prechecked {
    /// `link "name"` / `joint "name"` → 1-based line.
    pub lines: HashMap<String, u32>,
    /// Unknown elements (ignored), named with their line.
    pub warnings: Vec<String>,
}

/// Refuses elements nested deeper than [`MAX_XML_DEPTH`] (and DTD internal subsets, whose
/// entities could expand into deeper nesting) with one linear scan over the bytes, before any
/// recursive parser sees the text. Comments, CDATA, processing instructions and quoted
/// attribute values are skipped; anything malformed is left to the XML parser.
fn check_nesting(text: &str, source: &Path) -> Result<()> {
    let b = text.as_bytes();
    let (mut i, mut line, mut depth) = (0usize, 1u32, 0usize);
    let find = |from: usize, pat: &[u8]| -> usize {
        b.get(from..)
            .and_then(|rest| rest.windows(pat.len()).position(|w| w == pat))
            .map_or(b.len(), |p| from + p + pat.len())
    };
    let count_lines = |from: usize, to: usize| -> u32 {
        let n = bytecount_newlines(b.get(from..to.min(b.len())).unwrap_or_default());
        u32::try_from(n).unwrap_or(u32::MAX)
    };
    while i < b.len() {
        if b[i] != b'<' {
            if b[i] == b'\n' {
                line = line.saturating_add(1);
            }
            i += 1;
            continue;
        }
        let rest = &b[i..];
        let end = if rest.starts_with(b"<!--") {
            find(i + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            find(i + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            find(i + 2, b"?>")
        } else if rest.starts_with(b"<!") {
            let end = find(i + 2, b">");
            if b[i..end].contains(&b'[') {
                return Err(Error::Xml {
                    path: source.to_path_buf(),
                    message: format!(
                        "line {line}: a DOCTYPE with an internal subset (entity declarations) \
                         is not supported in a URDF"
                    ),
                });
            }
            end
        } else {
            // A start or end tag: up to the `>` outside quotes.
            let mut k = i + 1;
            let mut quote = None;
            while k < b.len() {
                match (quote, b[k]) {
                    (None, q @ (b'"' | b'\'')) => quote = Some(q),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                k += 1;
            }
            if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
            } else if k < b.len() && b[k - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    let name_end = rest
                        .iter()
                        .skip(1)
                        .position(|c| c.is_ascii_whitespace() || matches!(c, b'>' | b'/'))
                        .map_or(rest.len(), |p| p + 1);
                    return Err(Error::TooDeep {
                        path: source.to_path_buf(),
                        line,
                        element: String::from_utf8_lossy(&rest[1..name_end]).into_owned(),
                        limit: MAX_XML_DEPTH,
                    });
                }
            }
            k + 1
        };
        line = line.saturating_add(count_lines(i, end));
        i = end;
    }
    Ok(())
}

fn bytecount_newlines(t: &[u8]) -> usize {
    t.iter().filter(|&&b| b == b'\n').count()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn nesting(text: &str) -> Result<()> {
        check_nesting(text, Path::new("t.urdf"))
    }

    #[test]
    fn nesting_scan_counts_elements_only() {
        let deep = |n: usize| format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
        nesting(&deep(MAX_XML_DEPTH)).unwrap();
        let e = nesting(&format!("\n\n{}", deep(MAX_XML_DEPTH + 1))).unwrap_err();
        assert!(matches!(e, Error::TooDeep { line: 3, .. }), "{e:?}");
        // Self-closing tags, siblings, comments, CDATA, PIs and `>` or `<` in quotes do not
        // nest.
        let flat = format!(
            "<?xml version=\"1.0\"?><!-- <a><a> --><r>{}<![CDATA[<a><a>]]><b x=\"<a>\" y='/>'/></r>",
            "<a/><a></a>".repeat(10_000)
        );
        nesting(&flat).unwrap();
        let e = nesting("<!DOCTYPE r [<!ENTITY e \"<a>\">]><r>&e;</r>").unwrap_err();
        assert!(e.to_string().contains("internal subset"), "{e}");
    }
}
