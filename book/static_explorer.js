// The static explorer of the built book (elastolab). Every number it shows was computed by
// elastolab when the book was built (elastolab/presentation/static_explorer.py) and sits in the
// page as JSON; this script only looks the numbers up for the sliders' positions and hands them
// to Plotly.js (served from the site root, like this file). No physics runs here.
(function () {
  "use strict";

  function bytes(b64) {
    var text = atob(b64), out = new Uint8Array(text.length);
    for (var i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
    return out.buffer;
  }
  function float32(b64) { return new Float32Array(bytes(b64)); }
  function int8(b64) { return new Int8Array(bytes(b64)); }

  // Row-major offset of `index` (axis name -> position) over `dims` with `sizes` (axis -> length).
  function offset(dims, sizes, index) {
    var flat = 0;
    for (var k = 0; k < dims.length; k++) flat = flat * sizes[dims[k]] + index[dims[k]];
    return flat;
  }

  function formatResidual(value) {
    if (value === null || isNaN(value)) return "n/a";
    if (value < 1e-6) return "< 1e-6";
    return Number(value.toPrecision(3)).toString();
  }

  function Explorer(root) {
    var data = JSON.parse(root.querySelector("script.elx-data").textContent);
    this.root = root;
    this.data = data;
    this.figure = root.querySelector(".elx-figure");
    this.readout = root.querySelector(".elx-readout");
    this.sizes = {};
    this.signalSizes = {};
    var self = this;
    data.axes.forEach(function (axis) {
      self.sizes[axis.name] = axis.values.length;
      self.signalSizes[axis.name] = data.signals.nodes[axis.name].length;
    });
    this.residuals = {};
    this.signals = {};
    data.methods.forEach(function (m) {
      self.residuals[m.name] = float32(data.residuals[m.name].data);
      var s = data.signals.methods[m.name];
      self.signals[m.name] = {
        acceleration: int8(s.acceleration), accelerationScale: float32(s.acceleration_scale),
        correction: int8(s.correction), correctionScale: float32(s.correction_scale),
      };
    });
    this.times = data.signals.t.map(float32);
    this.inputs = Array.prototype.slice.call(root.querySelectorAll("input[type=range]"));
    this.select = root.querySelector("select");
    this.revision = 0;
    this.inputs.forEach(function (input) {
      input.addEventListener("input", function () { self.update(); });
    });
    this.select.addEventListener("change", function () { self.update(); });
    this.update();
  }

  Explorer.prototype.index = function () {
    var index = {};
    this.inputs.forEach(function (input) { index[input.dataset.axis] = parseInt(input.value, 10); });
    return index;
  };

  Explorer.prototype.axis = function (name) {
    return this.data.axes.filter(function (a) { return a.name === name; })[0];
  };

  Explorer.prototype.residual = function (method, index) {
    var r = this.data.residuals[method];
    return this.residuals[method][offset(r.dims, this.sizes, index)];
  };

  // The stored signal nearest to the sliders' case: {t, acceleration, correction, index}.
  Explorer.prototype.signal = function (method, index) {
    var nearest = {}, data = this.data.signals, s = data.methods[method], stored = this.signals[method];
    Object.keys(index).forEach(function (a) { nearest[a] = data.nearest[a][index[a]]; });
    var n = data.samples, i = offset(s.dims, this.signalSizes, nearest);
    var j = offset(s.correction_dims, this.signalSizes, nearest);
    var motion = data.motion;  // samples during the motion; y'' has its own scale before and after arrival
    var acceleration = new Float32Array(n), correction = new Float32Array(n);
    var a0 = stored.accelerationScale[2 * i] / 127, a1 = stored.accelerationScale[2 * i + 1] / 127;
    var c0 = stored.correctionScale[j] / 127;
    for (var k = 0; k < n; k++) {
      acceleration[k] = stored.acceleration[i * n + k] * (k < motion ? a0 : a1);
      correction[k] = stored.correction[j * n + k] * c0;
    }
    return { t: this.times[nearest.duration], acceleration: acceleration,
             correction: correction, index: nearest };
  };

  Explorer.prototype.describe = function (index, names) {
    var self = this;
    return names.map(function (name) {
      var axis = self.axis(name);
      return axis.label.split(" ").slice(-1)[0] + " = " + axis.values[index[name]] + " " + axis.unit;
    }).join(", ");
  };

  Explorer.prototype.update = function () {
    var began = performance.now(), self = this, data = this.data;
    var index = this.index(), method = this.select.value;
    this.inputs.forEach(function (input) {
      var axis = self.axis(input.dataset.axis), text = axis.values[index[axis.name]] + " " + axis.unit;
      input.setAttribute("aria-valuetext", text);
      self.root.querySelector("#" + CSS.escape(input.id) + "-value").textContent = text;
    });
    var residuals = data.methods.map(function (m) { return self.residual(m.name, index); });
    var drawn = this.signal(method, index), solid = this.signal("solid" in this.residuals ? "solid" : method, index);
    var label = data.methods.filter(function (m) { return m.name === method; })[0];
    var figure = data.figure, traces = figure.data;
    var stored = {};
    Object.keys(drawn.index).forEach(function (a) { stored[a] = data.signals.nodes[a][drawn.index[a]]; });
    traces[0].x = solid.t; traces[0].y = solid.acceleration;
    traces[0].visible = method !== "solid" && "solid" in this.residuals;
    traces[1].x = drawn.t; traces[1].y = drawn.acceleration; traces[1].name = label.label;
    traces[1].line.color = label.color;
    traces[2].x = drawn.t; traces[2].y = drawn.correction; traces[2].line.color = label.color;
    traces[3].y = residuals.map(function (r) { return isNaN(r) ? 0 : r; });
    traces[3].text = residuals.map(formatResidual);
    var arrival = parseFloat(this.axis("duration").values[stored.duration]);
    figure.layout.shapes.forEach(function (shape) { shape.x0 = arrival; shape.x1 = arrival; });
    figure.layout.datarevision = ++this.revision;
    Plotly.react(this.figure, traces, figure.layout, { responsive: true, displayModeBar: false });

    var names = data.axes.map(function (a) { return a.name; });
    var best = data.methods[residuals.reduce(function (b, r, i) { return r < residuals[b] ? i : b; }, 0)];
    this.readout.textContent = this.describe(index, names) + ". Residual acceleration after arrival: " +
      data.methods.map(function (m, i) { return m.label + " " + formatResidual(residuals[i]) + " m/s²"; }).join(", ") +
      "; lowest: " + best.label + ". Signals drawn for " + this.describe(stored, names) + ".";
    this.figure.setAttribute("aria-label", "Sensor II acceleration over time of " + label.label +
      (traces[0].visible ? " and solid" : "") + ", the TCP correction of " + label.label +
      ", and a bar of each method's residual acceleration (the numbers are in the text above).");
    this.root.dataset.redrawMs = (performance.now() - began).toFixed(1);
    this.root.dataset.revision = String(this.revision);
  };

  function start() {
    var roots = document.querySelectorAll(".elastolab-explorer");
    for (var i = 0; i < roots.length; i++) {
      if (!roots[i].dataset.ready) {
        new Explorer(roots[i]);
        roots[i].dataset.ready = "true";
      }
    }
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
