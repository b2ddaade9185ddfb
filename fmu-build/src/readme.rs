//! `docs/variables.md` carries each FMU's variable table between generated markers; this is
//! the splicing, kept out of the generic FMI layer (which only writes the table).

/// `readme` with the text between `<!-- variables:ID -->` and `<!-- /variables:ID -->` replaced
/// by `table` (unchanged when the markers are absent).
pub fn readme_with_variable_table(readme: &str, identifier: &str, table: &str) -> String {
    let (open, close) = (
        format!("<!-- variables:{identifier} -->\n"),
        format!("<!-- /variables:{identifier} -->"),
    );
    match (readme.find(&open), readme.find(&close)) {
        (Some(a), Some(b)) if a < b => {
            format!("{}{open}{table}{}", &readme[..a], &readme[b..])
        }
        _ => readme.to_string(),
    }
}
