// Accessibility repairs of markup this project does not write (elastolab): the theme's buttons,
// the bibliography's list roles, myst-nb's code toggles and the names of ipywidgets sliders. Each was a serious or
// critical axe-core violation (tests_browser/test_accessibility.py runs axe over every page).
// Served from the site root (book/assets.py) and loaded on every page (html_js_files).
(function () {
  "use strict";
  function repair(root) {
    // The theme's search buttons say "Search Ctrl+K" but are named "Search": name them by what they show.
    root.querySelectorAll("button.search-button-field[aria-label]").forEach(function (button) {
      button.removeAttribute("aria-label");
    });
    // The light/dark button is named "Color mode"; its icons' titles ("Light", "System Settings")
    // count as its visible text, which the name then lacks. The icons are decoration: drop the titles.
    root.querySelectorAll(".theme-switch-button svg").forEach(function (icon) {
      icon.querySelectorAll("title").forEach(function (title) { title.remove(); });
      icon.removeAttribute("aria-labelledby");
      icon.setAttribute("aria-hidden", "true");
    });
    // myst-nb's "Show code cell source" toggles (hide-input cells) are named "Toggle hidden
    // content", which their visible text lacks: let the visible text name them.
    root.querySelectorAll('summary[aria-label="Toggle hidden content"]').forEach(function (summary) {
      summary.removeAttribute("aria-label");
    });
    // The bibliography is a role=list whose entries carry the deprecated doc-biblioentry role.
    root.querySelectorAll('.citation-list > [role="doc-biblioentry"]').forEach(function (entry) {
      entry.setAttribute("role", "listitem");
    });
    // ipywidgets: a slider's handle and value box get the name its label shows.
    root.querySelectorAll(".widget-inline-hbox").forEach(function (widget) {
      var label = widget.querySelector(".widget-label");
      var name = label && label.textContent.trim();
      if (!name) return;
      widget.querySelectorAll("[role=slider], input, [contenteditable=true]").forEach(function (control) {
        if (!control.getAttribute("aria-label") && !control.getAttribute("aria-labelledby")) {
          control.setAttribute("aria-label", name);
        }
      });
    });
  }
  var pending = false;
  function schedule() {
    if (pending) return;
    pending = true;
    window.setTimeout(function () { pending = false; repair(document); }, 0);
  }
  function start() {
    repair(document);
    new MutationObserver(schedule).observe(document.body, { childList: true, subtree: true });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
