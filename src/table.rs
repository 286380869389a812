//! Plain-text tables for the terminal.

/// Renders rows under a header, each column as wide as its widest cell; numeric columns (every
/// cell a number or `-`, at least one a number) are right-aligned, text columns left-aligned.
pub fn render(header: &[&str], rows: &[Vec<String>]) -> String {
    let numeric: Vec<bool> = (0..header.len())
        .map(|c| {
            let cells = || rows.iter().filter_map(|r| r.get(c)).filter(|v| *v != "-");
            cells().next().is_some() && cells().all(|v| v.parse::<f64>().is_ok())
        })
        .collect();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, w))| match numeric[i] {
                false => format!("{c:<w$}"),
                true => format!("{c:>w$}"),
            })
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = line(header.to_vec());
    out.push('\n');
    out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len() - 1)));
    out.push('\n');
    for row in rows {
        out.push_str(&line(row.iter().map(String::as_str).collect()));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn columns_line_up() {
        let t = super::render(&["a", "value"], &[vec!["long name".into(), "1".into()]]);
        assert_eq!(t, "a          value\n----------------\nlong name      1\n");
    }

    #[test]
    fn a_dash_keeps_a_column_numeric() {
        let t = super::render(&["x"], &[vec!["12.5".into()], vec!["-".into()]]);
        assert_eq!(t, "   x\n----\n12.5\n   -\n");
    }
}
