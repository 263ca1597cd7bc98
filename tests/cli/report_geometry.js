// SPDX-License-Identifier: Apache-2.0
// Injected by report_browser.sh into a copy of an `mpgc report` page (tests/cli/): after load, it
// measures the page as laid out and writes the measurements as JSON into <pre id="geometry">,
// which `chromium --dump-dom` prints and report_geometry.py checks. Nothing here trusts the
// page's own script. Measured, in CSS px of the page as laid out:
// - the summary's box (#summary) and the table of contents' links against the sections;
// - per inline figure, its laid-out width, the smallest text of its <text> elements (font-size
//   in user units times the element's screen scale, getScreenCTM) and, for figures whose text is
//   glyph outlines (cairo), the height of the tallest glyph of every glyph set (cairo makes one
//   set per font and size), each glyph's box times its screen scale; the size the figure
//   declares (data-font-size) times the screen scale of the <svg>;
// - the hidden self-check element (no visible text) and the induced grammar's download link.
window.addEventListener('load', function () {
  var out = {};
  function box(el) {
    if (!el) return null;
    var r = el.getBoundingClientRect();
    return {top: r.top + window.scrollY, bottom: r.bottom + window.scrollY, width: r.width,
            height: r.height};
  }
  function scale(el) {
    var m = el.getScreenCTM();
    return m ? Math.hypot(m.c, m.d) : 0;  // the length of the user y axis on the screen
  }
  out.viewport = {width: window.innerWidth, height: window.innerHeight};
  out.page_height = document.documentElement.scrollHeight;
  out.summary = box(document.getElementById('summary'));
  out.contents = box(document.getElementById('contents'));
  out.sections = [];
  document.querySelectorAll('details[id]').forEach(function (d) { out.sections.push(d.id); });
  out.contents_links = [];
  document.querySelectorAll('#contents a').forEach(function (a) {
    out.contents_links.push(a.getAttribute('href'));
  });
  out.figures = [];
  document.querySelectorAll('figure svg').forEach(function (svg, i) {
    var f = {index: i, caption: '', width: svg.getBoundingClientRect().width, texts: 0,
             min_text_px: null, glyph_sets: {}, declared_px: null};
    var cap = svg.parentNode.querySelector('figcaption');
    if (cap) f.caption = cap.textContent;
    svg.querySelectorAll('text').forEach(function (t) {
      var size = parseFloat(t.getAttribute('font-size') || getComputedStyle(t).fontSize);
      var px = size * scale(t);
      f.texts++;
      if (f.min_text_px === null || px < f.min_text_px) f.min_text_px = px;
    });
    svg.querySelectorAll('use').forEach(function (u) {
      var href = u.getAttribute('xlink:href') || u.getAttribute('href') || '';
      var g = href.match(/glyph(\d+)-\d+$/);
      if (!g) return;
      var h = u.getBBox().height * scale(u);
      f.glyph_sets[g[1]] = Math.max(f.glyph_sets[g[1]] || 0, h);
    });
    f.scale = scale(svg);  // CSS px per user unit
    var declared = parseFloat(svg.getAttribute('data-font-size'));
    if (declared > 0) f.declared_px = declared * scale(svg);
    out.figures.push(f);
  });
  var check = document.getElementById('mpg-selfcheck');
  out.selfcheck = check ? {text: check.textContent, visible: check.getClientRects().length > 0}
                        : null;
  var link = document.querySelector('a[download]');
  var pre = document.getElementById('induced-grammar');
  out.download = null;
  if (link) {
    var href = link.getAttribute('href'), prefix = 'data:text/plain;charset=utf-8,';
    out.download = {name: link.getAttribute('download'),
                    data_url: href.indexOf(prefix) === 0,
                    same_as_shown: !!pre && href.indexOf(prefix) === 0 &&
                        decodeURIComponent(href.slice(prefix.length)) === pre.textContent};
  }
  var result = document.createElement('pre');
  result.id = 'geometry';
  result.textContent = JSON.stringify(out);
  document.body.appendChild(result);
});
