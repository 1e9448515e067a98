//! The HTML writer: one self-contained page, the style sheet and the check script inline,
//! every figure inline SVG and every equation MathML.

use super::{mathml, Block, Document};

/// `text` between backticks as `<code>` (after escaping), as Markdown shows it; an unpaired
/// backtick stays as it is.
fn code_spans(s: &str) -> String {
    let parts: Vec<&str> = s.split('`').collect();
    if parts.len() < 3 {
        return s.to_string();
    }
    let mut out = String::new();
    let pairs = (parts.len() - 1) / 2 * 2;
    for (i, p) in parts.iter().enumerate() {
        if i > 0 {
            out.push_str(if i > pairs {
                "`"
            } else if i % 2 == 1 {
                "<code>"
            } else {
                "</code>"
            });
        }
        out.push_str(p);
    }
    out
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:DejaVu Sans,Arial,sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.7em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:right}\
th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}caption{caption-side:top;text-align:left;font-weight:bold;padding:.3em 0}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\
.eq{display:flex;justify-content:space-between;font-family:DejaVu Sans Mono,monospace;background:#fafafa;padding:.4em .8em;margin:.5em 0}\
pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}nav a{display:inline-block;margin:0 .8em .2em 0}#vdyn-check{display:none}table.sortable th{cursor:pointer}table.sortable th:after{content:\" \\2195\";color:#999}";

const CHECK: &str = "<script>\nfunction vdynKey(c){var t=c.textContent.trim(),v=parseFloat(t);return isNaN(v)?t:v}\nfunction vdynSort(th){var tr=th.parentNode,i=Array.prototype.indexOf.call(tr.children,th),tb=tr.parentNode.parentNode.tBodies[0],rows=Array.prototype.slice.call(tb.rows),up=th.getAttribute('data-sorted')!=='up';for(var j=0;j<tr.children.length;j++){tr.children[j].removeAttribute('data-sorted')}th.setAttribute('data-sorted',up?'up':'down');rows.sort(function(a,b){var x=vdynKey(a.cells[i]),y=vdynKey(b.cells[i]);var c=(typeof x==='number'&&typeof y==='number')?x-y:String(x).localeCompare(String(y));return up?c:-c});for(var k=0;k<rows.length;k++){tb.appendChild(rows[k])}}\nfunction vdynSortCheck(){var t=document.querySelector('table.sortable');if(!t){return 'none'}var tb=t.tBodies[0],orig=Array.prototype.slice.call(tb.rows),r=vdynSortRun(t);for(var k=0;k<orig.length;k++){tb.appendChild(orig[k])}for(var j=0;j<orig.length;j++){if(tb.rows[j]!==orig[j]){r='not-restored'}}var h=t.tHead.rows[0].cells;for(var i=0;i<h.length;i++){h[i].removeAttribute('data-sorted')}return r}
function vdynSortRun(t){var th=t.tHead.rows[0].cells,col=-1;for(var i=1;i<th.length;i++){if(typeof vdynKey(t.tBodies[0].rows[0].cells[i])==='number'){col=i;break}}if(col<0){return 'no-numeric-column'}var ok=true;for(var pass=0;pass<2;pass++){vdynSort(th[col]);var v=Array.prototype.map.call(t.tBodies[0].rows,function(r){return vdynKey(r.cells[col])});for(var k=1;k<v.length;k++){if(pass===0?v[k]<v[k-1]:v[k]>v[k-1]){ok=false}}}return ok?'ok':'wrong-order'}\nwindow.vdynErrors=[];window.addEventListener('error',function(e){window.vdynErrors.push(String(e.message||e))});\nwindow.addEventListener('load',function(){var figs=document.querySelectorAll('figure svg'),bad=[];for(var i=0;i<figs.length;i++){var r=figs[i].getBoundingClientRect();if(!(r.width>0&&r.height>0)){bad.push(i)}}\nvar ext=(window.performance&&performance.getEntriesByType)?performance.getEntriesByType('resource').map(function(e){return e.name}):[];var imgs=document.images.length;\nvar eqs=document.querySelectorAll('.eq'),maths=document.querySelectorAll('.eq math'),flat=[];for(var j=0;j<maths.length;j++){var q=maths[j].getBoundingClientRect();if(!(q.width>0&&q.height>0)){flat.push(j)}}\nvar sorted=/vdyn-check/.test(location.hash)?vdynSortCheck():'not-asked';var ok=(sorted==='ok'||sorted==='none'||sorted==='not-asked')&&bad.length===0&&ext.length===0&&imgs===0&&window.vdynErrors.length===0&&figs.length>0&&maths.length===eqs.length&&flat.length===0;var c=document.getElementById('vdyn-check');c.textContent=(ok?'VDYN-CHECK-OK':'VDYN-CHECK-FAIL')+' figures='+figs.length+' empty='+bad.join(',')+' equations='+eqs.length+' mathml='+maths.length+' zero-size='+flat.join(',')+' sorted='+sorted+' requests='+ext.join(',')+' img='+imgs+' errors='+window.vdynErrors.join('|');});\n</script>";

impl Document {
    /// Renders the HTML page.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>");
        h.push_str(&esc(&self.title));
        h.push_str("</title><style>");
        h.push_str(STYLE);
        h.push_str("</style>");
        h.push_str(CHECK);
        h.push_str("</head><body>\n<h1>");
        h.push_str(&esc(&self.title));
        h.push_str("</h1>\n");
        for p in &self.intro {
            h.push_str(&format!("<p>{}</p>\n", code_spans(&esc(p))));
        }
        h.push_str("<nav>");
        for s in &self.sections {
            h.push_str(&format!(
                "<a href=\"#s{}\">{} {}</a>",
                s.id,
                s.id,
                esc(&s.title)
            ));
        }
        h.push_str("</nav>\n");
        let mut eq = 0;
        for s in &self.sections {
            h.push_str(&format!(
                "<section id=\"s{}\"><h2>{} {}</h2>\n",
                s.id,
                s.id,
                esc(&s.title)
            ));
            for b in &s.blocks {
                match b {
                    Block::Para(p) => h.push_str(&format!("<p>{}</p>\n", code_spans(&esc(p)))),
                    Block::Eq(e) => {
                        eq += 1;
                        let body = mathml(&e.tex).unwrap_or_else(|| {
                            format!("<span class=\"eqtext\">{}</span>", esc(&e.text))
                        });
                        h.push_str(&format!(
                            "<div class=\"eq\">{body}<span>({eq})</span></div>\n"
                        ));
                    }
                    Block::Table(c, head, rows) => {
                        h.push_str(&format!("<table><caption>{}</caption><tr>", esc(c)));
                        for x in head {
                            h.push_str(&format!("<th>{}</th>", esc(x)));
                        }
                        h.push_str("</tr>\n");
                        for r in rows {
                            h.push_str("<tr>");
                            for x in r {
                                h.push_str(&format!("<td>{}</td>", esc(x)));
                            }
                            h.push_str("</tr>\n");
                        }
                        h.push_str("</table>\n");
                    }
                    Block::Figure(f) => {
                        let svg = f.svg.find("<svg").map_or("", |i| &f.svg[i..]);
                        h.push_str(&format!(
                            "<figure id=\"{}\" role=\"img\" aria-label=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
                            esc(&f.stem),
                            esc(&f.caption),
                            svg,
                            esc(&f.caption)
                        ))
                    }
                    Block::Pre(t) => h.push_str(&format!("<pre>{}</pre>\n", esc(t))),
                    Block::Sortable(t) => {
                        h.push_str(&format!(
                            "<table class=\"sortable\"><caption>{}</caption><thead><tr>",
                            esc(&t.caption)
                        ));
                        for x in &t.head {
                            h.push_str(&format!(
                                "<th onclick=\"vdynSort(this)\" title=\"sort\">{}</th>",
                                esc(x)
                            ));
                        }
                        h.push_str("</tr></thead><tbody>\n");
                        for (r, link) in t.rows.iter().zip(&t.links) {
                            h.push_str("<tr>");
                            for (i, x) in r.iter().enumerate() {
                                match link {
                                    Some(l) if i == 0 => h.push_str(&format!(
                                        "<td><a href=\"{}\">{}</a></td>",
                                        esc(l),
                                        esc(x)
                                    )),
                                    _ => h.push_str(&format!("<td>{}</td>", esc(x))),
                                }
                            }
                            h.push_str("</tr>\n");
                        }
                        h.push_str("</tbody></table>\n");
                    }
                }
            }
            h.push_str("</section>\n");
        }
        h.push_str("<div id=\"vdyn-check\">pending</div>\n</body></html>\n");
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_spans_pair_backticks_and_leave_an_odd_one() {
        assert_eq!(
            code_spans("run `vdyn report` now"),
            "run <code>vdyn report</code> now"
        );
        assert_eq!(code_spans("a `b` c `d"), "a <code>b</code> c `d");
        assert_eq!(code_spans("no ticks"), "no ticks");
    }
}
