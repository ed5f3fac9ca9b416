//! docs/scene-format.md is kept next to the serde structs: every key and every value
//! spelling the structs accept must appear in it.

#[test]
fn every_key_is_documented() {
    let src = include_str!("../src/scene/format.rs");
    let doc = include_str!("../docs/scene-format.md");
    let mut missing = Vec::new();
    // Struct fields: `pub name:` (renamed ones via `rename = "..."`).
    for line in src.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("pub ") {
            if let Some((name, _)) = rest.split_once(':') {
                if !name.contains(' ')
                    && !name.contains('(')
                    && name != "kind"
                    && !documented(doc, name)
                {
                    missing.push(name.to_string());
                }
            }
        }
        if let Some(i) = t.find("rename = \"") {
            let name = &t[i + 10..];
            let name = &name[..name.find('"').unwrap()];
            if !documented(doc, name) {
                missing.push(name.to_string());
            }
        }
    }
    // Enum variants of kebab-case enums: PascalCase → kebab-case.
    let mut in_kebab_enum = false;
    for line in src.lines() {
        let t = line.trim();
        if t.contains("rename_all = \"kebab-case\"") {
            in_kebab_enum = true;
            continue;
        }
        if in_kebab_enum && t == "}" {
            in_kebab_enum = false;
        }
        if in_kebab_enum
            && !t.starts_with("pub enum")
            && !t.starts_with("//")
            && !t.starts_with('#')
        {
            let ident: String = t.chars().take_while(|c| c.is_alphanumeric()).collect();
            if !ident.is_empty() && ident.chars().next().unwrap().is_uppercase() {
                let mut kebab = String::new();
                for (i, c) in ident.chars().enumerate() {
                    if c.is_uppercase() && i > 0 {
                        kebab.push('-');
                    }
                    kebab.push(c.to_ascii_lowercase());
                }
                if !doc.contains(&format!("`{kebab}`")) && !doc.contains(&format!("\"{kebab}\"")) {
                    missing.push(kebab);
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "keys or values not in docs/scene-format.md: {missing:?}"
    );
}

/// A key counts as documented when the doc shows it as `key`, [key], [[key]] or `key =`.
fn documented(doc: &str, name: &str) -> bool {
    [
        format!("`{name}`"),
        format!("[{name}"),
        format!("[[{name}"),
        format!("{name} = "),
    ]
    .iter()
    .any(|p| doc.contains(p.as_str()))
}
