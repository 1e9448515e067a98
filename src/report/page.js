function vdynKey(c){var d=c.getAttribute('data-value');if(d!==null&&!isNaN(parseFloat(d))){return parseFloat(d)}var t=c.textContent.trim(),v=parseFloat(t);return isNaN(v)?t:v}
function vdynSort(th){var tr=th.parentNode,i=Array.prototype.indexOf.call(tr.children,th),tb=tr.parentNode.parentNode.tBodies[0],rows=Array.prototype.slice.call(tb.rows),up=th.getAttribute('data-sorted')!=='up';
for(var j=0;j<tr.children.length;j++){tr.children[j].removeAttribute('data-sorted')}th.setAttribute('data-sorted',up?'up':'down');
rows.sort(function(a,b){var x=vdynKey(a.cells[i]),y=vdynKey(b.cells[i]);var c=(typeof x==='number'&&typeof y==='number')?x-y:String(x).localeCompare(String(y));
return up?c:-c});for(var k=0;k<rows.length;k++){tb.appendChild(rows[k])}}
function vdynSortCheck(){var ts=document.querySelectorAll('table.sortable'),r='none';for(var n=0;n<ts.length;n++){var q=vdynSortOne(ts[n]);if(r==='none'||r==='ok'){r=q}}return r}
function vdynSortOne(t){var tb=t.tBodies[0],orig=Array.prototype.slice.call(tb.rows),r=vdynSortRun(t);
for(var k=0;k<orig.length;k++){tb.appendChild(orig[k])}for(var j=0;j<orig.length;j++){if(tb.rows[j]!==orig[j]){r='not-restored'}}var h=t.tHead.rows[0].cells;
for(var i=0;i<h.length;i++){h[i].removeAttribute('data-sorted')}return r}
function vdynWide(){var ts=document.querySelectorAll('table'),w=[];for(var i=0;i<ts.length;i++){var t=ts[i],c=t.parentNode.clientWidth,x=Math.max(t.scrollWidth,t.getBoundingClientRect().width);
if(x>c+0.5){w.push((t.caption?t.caption.textContent.split(':')[0]:'table '+i).replace(/ /g,'_')+'='+Math.round(x)+'px-in-'+c+'px')}}return w}
function vdynSortRun(t){var th=t.tHead.rows[0].cells,col=-1;for(var i=1;i<th.length;i++){if(typeof vdynKey(t.tBodies[0].rows[0].cells[i])==='number'){col=i;
break}}if(col<0){return 'no-numeric-column'}var ok=true;for(var pass=0;pass<2;pass++){vdynSort(th[col]);
var v=Array.prototype.map.call(t.tBodies[0].rows,function(r){return vdynKey(r.cells[col])});
for(var k=1;k<v.length;k++){if(pass===0?v[k]<v[k-1]:v[k]>v[k-1]){ok=false}}}return ok?'ok':'wrong-order'}
window.vdynErrors=[];window.addEventListener('error',function(e){window.vdynErrors.push(String(e.message||e))});
window.addEventListener('load',function(){var figs=document.querySelectorAll('figure svg'),bad=[];
for(var i=0;i<figs.length;i++){var r=figs[i].getBoundingClientRect();if(!(r.width>0&&r.height>0)){bad.push(i)}}
var ext=(window.performance&&performance.getEntriesByType)?performance.getEntriesByType('resource').map(function(e){return e.name}):[];
var imgs=document.images.length;
var eqs=document.querySelectorAll('.eq'),maths=document.querySelectorAll('.eq math'),flat=[];
for(var j=0;j<maths.length;j++){var q=maths[j].getBoundingClientRect();if(!(q.width>0&&q.height>0)){flat.push(j)}}
var sorted=/vdyn-check/.test(location.hash)?vdynSortCheck():'not-asked',wide=vdynWide();var ok=wide.length===0&&(sorted==='ok'||sorted==='none'||sorted==='not-asked')&&bad.length===0&&ext.length===0&&imgs===0&&window.vdynErrors.length===0&&
figs.length>0&&maths.length===eqs.length&&flat.length===0;
var c=document.getElementById('vdyn-check');c.textContent=(ok?'VDYN-CHECK-OK':'VDYN-CHECK-FAIL')+' figures='+figs.length+' empty='+bad.join(',')+' equations='+eqs.length+' mathml='+maths.length+
' zero-size='+flat.join(',')+' sorted='+sorted+' wide='+wide.join(',')+' requests='+ext.join(',')+' img='+imgs+' errors='+window.vdynErrors.join('|');
});
