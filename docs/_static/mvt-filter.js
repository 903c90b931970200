// A filter box above every table marked searchable (the differences from Release 2, the
// validation summary, the MATLAB table): rows that do not contain the typed text are hidden.
document.addEventListener("DOMContentLoaded", function () {
  document.querySelectorAll("div.mvt-searchable table, table.mvt-searchable").forEach(
    function (table, i) {
      var box = document.createElement("input");
      box.type = "search";
      box.placeholder = "filter rows";
      box.className = "mvt-filter form-control";
      box.setAttribute("aria-label", "filter the rows of this table");
      box.id = "mvt-filter-" + i;
      table.parentNode.insertBefore(box, table);
      box.addEventListener("input", function () {
        var q = box.value.toLowerCase();
        table.querySelectorAll("tbody tr").forEach(function (tr) {
          tr.style.display = tr.textContent.toLowerCase().indexOf(q) >= 0 ? "" : "none";
        });
      });
    });
});

// A page marked searchable as a whole (the differences from Release 2): one box filters the
// rows of all its tables.
document.addEventListener("DOMContentLoaded", function () {
  var marker = document.querySelector(".mvt-searchable-page");
  if (!marker) return;
  var box = document.createElement("input");
  box.type = "search";
  box.placeholder = "filter the rows of every table on this page";
  box.className = "mvt-filter form-control";
  box.id = "mvt-filter-page";
  marker.appendChild(box);
  box.addEventListener("input", function () {
    var q = box.value.toLowerCase();
    document.querySelectorAll("article table tbody tr").forEach(function (tr) {
      tr.style.display = tr.textContent.toLowerCase().indexOf(q) >= 0 ? "" : "none";
    });
  });
});
