// Tell require.js where anywidget's front end is: in this site, beside this file, whatever the
// page's depth and whether the site is opened from disk (file://) or served. The HTML manager
// asks require.js first and falls back to a CDN only for a module it cannot find.
(function () {
  var here = document.currentScript.src.replace(/[^/]*$/, "");
  window.require.config({ paths: { anywidget: here + "widgets/anywidget/index" } });
})();
