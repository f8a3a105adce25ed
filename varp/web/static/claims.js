/* The claims page's filter box and column sort (varp.web; no library, nothing fetched).
 * Any table with class "sortable" sorts by a column when its header is clicked (again: reversed);
 * the box #claims-filter keeps the rows of #claims whose text contains what is typed (any case), and
 * the checkbox #claims-stated (ticked when the page opens) only the rows whose data-source is "stated". */
(function () {
  "use strict";

  function cellValue(row, index) {
    var text = row.cells[index] ? row.cells[index].textContent.trim() : "";
    var number = parseFloat(text);
    return { text: text.toLowerCase(), number: /^-?[0-9.]/.test(text) && !isNaN(number) ? number : null };
  }

  function compare(a, b) {
    if (a.number !== null && b.number !== null) { return a.number - b.number; }
    if (a.number !== null) { return -1; }
    if (b.number !== null) { return 1; }
    return a.text < b.text ? -1 : a.text > b.text ? 1 : 0;
  }

  function makeSortable(table) {
    var headers = table.tHead ? table.tHead.rows[0].cells : [];
    Array.prototype.forEach.call(headers, function (th, index) {
      th.setAttribute("role", "button");
      th.setAttribute("tabindex", "0");
      th.title = "sort by this column";
      function sort() {
        var ascending = th.getAttribute("aria-sort") !== "ascending";
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.forEach(function (row, i) { row.dataset.order = String(i); });
        rows.sort(function (r, s) {
          var c = compare(cellValue(r, index), cellValue(s, index));
          return (ascending ? c : -c) || (Number(r.dataset.order) - Number(s.dataset.order));
        });
        rows.forEach(function (row) { body.appendChild(row); });
        Array.prototype.forEach.call(headers, function (h) { h.removeAttribute("aria-sort"); });
        th.setAttribute("aria-sort", ascending ? "ascending" : "descending");
      }
      th.addEventListener("click", sort);
      th.addEventListener("keydown", function (event) {
        if (event.key === "Enter" || event.key === " ") { event.preventDefault(); sort(); }
      });
    });
  }

  function makeFilter(box, table, counter, stated) {
    var rows = table.tBodies[0].rows;
    function apply() {
      var words = box.value.toLowerCase().trim();
      var shown = 0;
      Array.prototype.forEach.call(rows, function (row) {
        var keep = (!words || row.textContent.toLowerCase().indexOf(words) !== -1) &&
          (!stated || !stated.checked || row.dataset.source === "stated");
        row.hidden = !keep;
        if (keep) { shown += 1; }
      });
      if (counter) {
        counter.textContent = shown + " of " + rows.length + " claims" +
          (stated && stated.checked ? " (the paper's stated claims)" : "");
      }
    }
    box.addEventListener("input", apply);
    if (stated) { stated.addEventListener("change", apply); }
    apply();
  }

  document.addEventListener("DOMContentLoaded", function () {
    Array.prototype.forEach.call(document.querySelectorAll("table.sortable"), makeSortable);
    var box = document.getElementById("claims-filter");
    var table = document.getElementById("claims");
    if (box && table) {
      makeFilter(box, table, document.getElementById("claims-count"), document.getElementById("claims-stated"));
    }
  });
}());
