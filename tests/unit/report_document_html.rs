//! The unit tests of `vdyn::report::document::html` (src/report/document/html.rs).

use vdyn::report::document::html::*;
use vdyn::report::document::Document;

#[test]
fn assets_inline_without_closing_their_element() {
    let css = style();
    assert!(!css.contains('\n') && css.starts_with("body{") && css.ends_with('}'));
    assert!(!css.contains("</style") && !SCRIPT.contains("</script"));
    assert!(SCRIPT.ends_with(";\n") && SCRIPT.contains("function vdynSort(th)"));
}

#[test]
fn page_holds_style_script_and_check_element() {
    let doc = Document {
        title: "t <&>".into(),
        intro: vec!["run `vdyn report`".into()],
        sections: vec![],
    };
    let h = doc.to_html();
    assert!(
        h.contains("<title>t &lt;&amp;&gt;</title><style>body{"),
        "{h}"
    );
    assert!(h.contains("</style><script>\nfunction vdynKey(c)"));
    assert!(h.contains("<p>run <code>vdyn report</code></p>"));
    assert!(h.ends_with("<div id=\"vdyn-check\">pending</div>\n</body></html>\n"));
}

#[test]
fn code_spans_pair_backticks_and_leave_an_odd_one() {
    assert_eq!(
        code_spans("run `vdyn report` now"),
        "run <code>vdyn report</code> now"
    );
    assert_eq!(code_spans("a `b` c `d"), "a <code>b</code> c `d");
    assert_eq!(code_spans("no ticks"), "no ticks");
}
