//! The `-o` template: a path with `{name}`, `{ext}`, `{view}`, `{n}` (or `{index}`) and
//! `{output}` placeholders (`{{` and `}}` for literal braces), expanded once per image.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One piece of a template.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Part {
    Text(String),
    Name,
    Ext,
    View,
    Index,
    Output,
}

/// What the placeholders of one image stand for.
#[derive(Clone, Copy, Debug)]
pub struct Fields<'a> {
    /// The input file's stem.
    pub name: &'a str,
    /// The input file's extension, without the dot.
    pub ext: &'a str,
    pub view: &'a str,
    /// The view's index among the views of its mesh (0-based).
    pub index: usize,
    /// The output's name (`color`, ...).
    pub output: &'a str,
}

/// A parsed `-o` value.
#[derive(Clone, Debug)]
pub struct Template {
    /// The value as given, kept as is when it has no placeholders (so a non-UTF-8 path
    /// works as before).
    given: PathBuf,
    parts: Vec<Part>,
}

impl Template {
    /// Parses `path`; an unknown placeholder or an unmatched brace is an error naming it.
    pub fn parse(path: &Path) -> Result<Template> {
        let Some(text) = path.to_str() else {
            return Ok(Template {
                given: path.to_path_buf(),
                parts: Vec::new(),
            });
        };
        let bad = |why: String| Error::invalid(format!("--output {text}: {why}"));
        let mut parts = Vec::new();
        let mut literal = String::new();
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '{' if chars.peek() == Some(&'{') => {
                    chars.next();
                    literal.push('{');
                }
                '}' if chars.peek() == Some(&'}') => {
                    chars.next();
                    literal.push('}');
                }
                '}' => return Err(bad("an unmatched '}' (write '}}' for a brace)".into())),
                '{' => {
                    let mut key = String::new();
                    loop {
                        match chars.next() {
                            Some('}') => break,
                            Some(k) => key.push(k),
                            None => {
                                return Err(bad(format!(
                                    "'{{{key}' is not closed (write '{{{{' for a brace)"
                                )))
                            }
                        }
                    }
                    let part = match key.as_str() {
                        "name" => Part::Name,
                        "ext" => Part::Ext,
                        "view" => Part::View,
                        // `{index}` for the help text, where clap turns `{n}` into a line break.
                        "n" | "index" => Part::Index,
                        "output" => Part::Output,
                        _ => {
                            return Err(bad(format!(
                                "unknown placeholder '{{{key}}}' (known: {{name}}, {{ext}}, \
                                 {{view}}, {{n}} or {{index}}, {{output}})"
                            )))
                        }
                    };
                    if !literal.is_empty() {
                        parts.push(Part::Text(std::mem::take(&mut literal)));
                    }
                    parts.push(part);
                }
                _ => literal.push(c),
            }
        }
        if !literal.is_empty() {
            parts.push(Part::Text(literal));
        }
        Ok(Template {
            given: path.to_path_buf(),
            parts,
        })
    }

    /// True when the template has at least one placeholder.
    pub fn has_placeholders(&self) -> bool {
        self.parts.iter().any(|p| !matches!(p, Part::Text(_)))
    }

    /// True when the template has an `{output}` placeholder.
    pub fn has_output(&self) -> bool {
        self.parts.contains(&Part::Output)
    }

    /// The value as the user gave it, for messages.
    pub fn given(&self) -> &Path {
        &self.given
    }

    /// The path of one image.
    pub fn expand(&self, fields: &Fields<'_>) -> PathBuf {
        if !self.has_placeholders() && !self.given.to_str().is_some_and(|t| t.contains(['{', '}']))
        {
            // Also the only way a non-UTF-8 path comes back.
            return self.given.clone();
        }
        let mut out = String::new();
        for part in &self.parts {
            match part {
                Part::Text(t) => out.push_str(t),
                Part::Name => out.push_str(fields.name),
                Part::Ext => out.push_str(fields.ext),
                Part::View => out.push_str(fields.view),
                Part::Index => out.push_str(&fields.index.to_string()),
                Part::Output => out.push_str(fields.output),
            }
        }
        PathBuf::from(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields() -> Fields<'static> {
        Fields {
            name: "bunny",
            ext: "obj",
            view: "iso",
            index: 3,
            output: "color",
        }
    }

    fn expand(t: &str) -> String {
        Template::parse(Path::new(t))
            .expect(t)
            .expand(&fields())
            .display()
            .to_string()
    }

    #[test]
    fn placeholders_expand() {
        assert_eq!(expand("out/{name}-{view}.png"), "out/bunny-iso.png");
        assert_eq!(
            expand("{name}.{ext}/{n}_{output}.png"),
            "bunny.obj/3_color.png"
        );
        assert_eq!(expand("{{name}}-{n}.png"), "{name}-3.png");
        assert_eq!(expand("{index}.png"), "3.png");
        assert_eq!(expand("plain.png"), "plain.png");
        assert!(!Template::parse(Path::new("a{{b}}.png"))
            .unwrap()
            .has_placeholders());
        assert!(Template::parse(Path::new("{n}.png"))
            .unwrap()
            .has_placeholders());
    }

    #[test]
    fn bad_templates_are_named() {
        for (t, needle) in [
            ("{nmae}.png", "{nmae}"),
            ("{name.png", "not closed"),
            ("name}.png", "unmatched"),
        ] {
            let e = Template::parse(Path::new(t)).unwrap_err().to_string();
            assert!(e.contains("--output") && e.contains(needle), "{t}: {e}");
        }
    }
}
