/* The web edition's explorers (varp.web.explorer, issue 27): Fig 3's Kelly robot and Fig 17's S^2
 * scene re-run in the browser when a slider moves, offline, with no library.
 *
 * The models are a JavaScript twin of varp's compiled loops, written next to what they mirror and
 * pinned to varp by tests/browser/test_explorer.py on every row of data/kelly_experiments.csv and
 * data/sphere_experiments.csv:
 *   kellyRun   forward Euler (eqs 29-32) of the plant (eq 5) under the thrusts of eqs 20-23, with
 *              grad V of eq 7 (varp.kelly.compiled.trajectory, varp.potentials.planar_gradient)
 *   sphereRun  eq 52 under the control field of eq 42, with eq 53's exp, log and transport
 *              (varp.mvarp.compiled.trajectory, varp.manifolds.compiled)
 * The rows (set-ups built by varp.kelly.setups and varp.mvarp.setups) and the sliders (those of
 * varp.explorers, with their checks' messages) come from the page's JSON, written by varp.web.explorer.
 *
 * window.varpExplorer.run(params) runs one experiment: params are papermill's names
 * ({experiment: "fig03", alpha: 0.4}; names left out take the table's values); it returns the run's
 * columns named as varp's tables (t x y u v theta omega FR FL; step t x1 x2 x3 v1 v2 v3 on S^2), or
 * throws an Error whose message is varp's.
 */
(function () {
  "use strict";

  var TWO_PI = 2.0 * Math.PI;

  // ---------------------------------------------------------------- messages, as varp's checks word them
  function pyRepr(x) {            // Python's repr of a float (or of a string, quoted)
    if (typeof x === "string") { return pyString(x); }
    if (typeof x !== "number") { return String(x); }
    if (isNaN(x)) { return "nan"; }
    if (!isFinite(x)) { return x > 0 ? "inf" : "-inf"; }
    if (x === 0) { return Object.is(x, -0) ? "-0.0" : "0.0"; }
    var parts = x.toExponential().split("e"), exp = Number(parts[1]);
    if (exp < -4 || exp >= 16) {                 // Python's shortest repr switches to an exponent here
      return parts[0] + "e" + (exp < 0 ? "-" : "+") + (Math.abs(exp) < 10 ? "0" : "") + Math.abs(exp);
    }
    var s = String(x);
    return /[.e]/.test(s) ? s : s + ".0";
  }

  function pyString(text) {       // Python's repr of a str
    var quote = text.indexOf("'") >= 0 && text.indexOf('"') < 0 ? '"' : "'";
    return quote + text.replace(/\\/g, "\\\\").replace(new RegExp(quote, "g"), "\\" + quote) + quote;
  }

  function pyList(v) { return "[" + Array.prototype.map.call(v, pyRepr).join(", ") + "]"; }

  function fmtG(x, p) {            // Python's format(x, ".<p>g")
    if (!isFinite(x)) { return isNaN(x) ? "nan" : (x > 0 ? "inf" : "-inf"); }
    if (x === 0) { return "0"; }
    var parts = x.toExponential(p - 1).split("e"), e = Number(parts[1]);
    if (e < -4 || e >= p) {
      return parts[0].replace(/\.?0+$/, "") + "e" + (e < 0 ? "-" : "+") + (Math.abs(e) < 10 ? "0" : "") + Math.abs(e);
    }
    return x.toFixed(Math.max(0, p - 1 - e)).replace(/(\.\d*?)0+$/, "$1").replace(/\.$/, "");
  }

  function pyFloat(text) {         // Python's float(text) of a link's value, or the text if it is none
    var t = text.trim();
    if (/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(t)) { return Number(t); }
    if (/^[+-]?(inf|infinity)$/i.test(t)) { return t[0] === "-" ? -Infinity : Infinity; }
    if (/^[+-]?nan$/i.test(t)) { return NaN; }
    return text;
  }

  var MAX_MAGNITUDE = 1e100;      // varp.checks.MAX_MAGNITUDE
  var MAX_SPHERE_STEP = 2.5;       // varp.mvarp.model.MAX_SPHERE_STEP
  var ANTIPODAL_TOL = 1e-6;        // varp.manifolds.Sphere's antipodal_tol

  function number(name, value) {  // what varp.checks.finite_real accepts: a number, not text or a flag
    if (typeof value !== "number") {
      throw new Error(name + " must be a finite real number, got " + pyRepr(value));
    }
    return value;
  }

  var CHECKS = {
    finite_real: function (name, v) {
      v = number(name, v);
      if (!isFinite(v)) { throw new Error(name + " must be finite, got " + pyRepr(v)); }
      if (Math.abs(v) > MAX_MAGNITUDE) {
        throw new Error(name + " = " + pyRepr(v) + " is beyond 1e+100 in size, where the arithmetic of a step would overflow");
      }
      return v;
    },
    positive: function (name, v) {
      v = CHECKS.finite_real(name, v);
      if (!(v > 0)) { throw new Error(name + " must be > 0, got " + pyRepr(v)); }
      return v;
    },
    nonnegative: function (name, v) {
      v = CHECKS.finite_real(name, v);
      if (!(v >= 0)) { throw new Error(name + " must be >= 0, got " + pyRepr(v)); }
      return v;
    }
  };

  // ---------------------------------------------------------------- exp, sin, cos (varp.elementary)
  // varp's loops call varp.elementary's exp, sin and cos, written in IEEE 754's basic operations so that
  // a run is the same bits on every CPU; these are the same operations in the same order (Math.exp,
  // Math.sin and Math.cos differ from the C library's in the last bit, which the orbit after arrival
  // amplifies). The constants are varp.elementary's, as Python prints them (tests compare them).
  var EL = {
    EXP_N: 32, INV_LN2_N: 46.16624130844683, LN2_N_HI: 0.021660849392446835, LN2_N_LO: 5.145609244655338e-14,
    EXP_T_HI: [1.0, 1.0218971486541166, 1.0442737824274138, 1.0671404006768237, 1.0905077326652577,
      1.1143867425958924, 1.1387886347566916, 1.1637248587775775, 1.189207115002721, 1.215247359980469,
      1.241857812073484, 1.2690509571917332, 1.2968395546510096, 1.3252366431597413, 1.3542555469368927,
      1.383909881963832, 1.4142135623730951, 1.4451808069770467, 1.4768261459394993, 1.5091644275934228,
      1.5422108254079407, 1.5759808451078865, 1.6104903319492543, 1.645755478153965, 1.681792830507429,
      1.718619298122478, 1.7562521603732995, 1.7947090750031072, 1.8340080864093424, 1.8741676341103,
      1.9152065613971474, 1.9571441241754002],
    EXP_T_LO: [0.0, 5.109225028973444e-17, 8.551889705537965e-17, -7.899853966841582e-17,
      -3.046782079812471e-17, 1.0410278456845571e-16, 8.912812676025408e-17, 3.8292048369240935e-17,
      3.982015231465646e-17, -7.712630692681488e-17, 4.658027591836937e-17, 2.667932131342186e-18,
      2.5382502794888315e-17, -2.8587312100388614e-17, 7.70094837980299e-17, -6.770511658794786e-17,
      -9.667293313452913e-17, -3.0237581349939873e-17, -3.483994556892796e-17, -1.016455327754295e-16,
      7.949834809697621e-17, -1.0136916471278304e-17, 2.4707192569797888e-17, -1.0125679913674773e-16,
      8.199010020581497e-17, -1.851380418263111e-17, 2.960140695448873e-17, 1.8227458427912087e-17,
      3.283107224245627e-17, -6.122763413004143e-17, -1.0619946056195963e-16, 8.960767791036668e-17],
    EXP_OVER: 709.782712893384, EXP_UNDER: -745.1332191019412,
    PIO2_1: 1.570796325802803, PIO2_2: 9.920935791635221e-10, PIO2_3: 5.170182981794105e-19,
    TWO_OVER_PI: 0.6366197723675814, TWO_PI: 6.283185307179586, REDUCE_BY_FMOD: 4194304.0
  };
  function factorial(n) { var f = 1.0; for (var i = 2; i <= n; i++) { f *= i; } return f; }   // exact to 22!
  EL.EXP_TAYLOR = []; EL.SIN_TAYLOR = []; EL.COS_TAYLOR = [];
  (function () {
    var n;
    for (n = 2; n < 7; n++) { EL.EXP_TAYLOR.push(1.0 / factorial(n)); }
    for (n = 1; n < 10; n++) { EL.SIN_TAYLOR.push((n % 2 ? -1.0 : 1.0) / factorial(2 * n + 1)); }
    for (n = 1; n < 11; n++) { EL.COS_TAYLOR.push((n % 2 ? -1.0 : 1.0) / factorial(2 * n)); }
  }());
  var POW2_AT = 1074, POW2 = new Float64Array(POW2_AT + 1024);   // varp.elementary.POW2: POW2[POW2_AT + j] = 2^j
  (function () {                                                 // exactly, for -1074 <= j <= 1023
    var p = 1.0, j;
    for (j = 0; j <= 1023; j++) { POW2[POW2_AT + j] = p; p *= 2.0; }
    for (p = 0.5, j = -1; j >= -POW2_AT; j--) { POW2[POW2_AT + j] = p; p *= 0.5; }
  }());
  EL.POW2_AT = POW2_AT; EL.POW2 = POW2;

  function varpExp(x) {                           // varp.elementary.exp
    if (x !== x) { return x; }
    if (x > EL.EXP_OVER) { return Infinity; }
    if (x < EL.EXP_UNDER) { return 0.0; }
    var k = Math.floor(x * EL.INV_LN2_N + 0.5), T = EL.EXP_TAYLOR;
    var r = (x - k * EL.LN2_N_HI) - k * EL.LN2_N_LO, q = r + r * r * horner(T, r);
    var j = k & (EL.EXP_N - 1), m = (k - j) / EL.EXP_N;                       // k = 32 m + j
    var p = EL.EXP_T_HI[j] + (EL.EXP_T_LO[j] + EL.EXP_T_HI[j] * q);    // 2^(j/32) e^r
    if (m >= -1022 && m <= 1023) { return p * POW2[POW2_AT + m]; }      // 2^m a normal double
    var half = Math.floor(m / 2);
    return p * POW2[POW2_AT + half] * POW2[POW2_AT + m - half];
  }

  function quadrant(x) {                          // varp.elementary._quadrant: x = k pi/2 + r
    if (Math.abs(x) >= EL.REDUCE_BY_FMOD) { x = x % EL.TWO_PI; }       // C's fmod, exact
    var k = Math.floor(x * EL.TWO_OVER_PI + 0.5);
    return [k & 3, ((x - k * EL.PIO2_1) - k * EL.PIO2_2) - k * EL.PIO2_3];
  }

  function horner(c, z) {                         // varp.elementary._horner
    var p = c[c.length - 1];
    for (var j = c.length - 2; j >= 0; j--) { p = p * z + c[j]; }
    return p;
  }

  function sinR(r) { var r2 = r * r; return r + r * r2 * horner(EL.SIN_TAYLOR, r2); }    // varp.elementary._sin_r
  function cosR(r) { var r2 = r * r; return 1.0 + r2 * horner(EL.COS_TAYLOR, r2); }      // varp.elementary._cos_r

  function varpCosSin(x) {                        // varp.elementary.cos_sin
    if (!(Math.abs(x) < Infinity)) { return [x - x, x - x]; }
    if (x === 0.0) { return [1.0, x]; }
    var q = quadrant(x), c = cosR(q[1]), s = sinR(q[1]);
    return q[0] === 0 ? [c, s] : q[0] === 1 ? [-s, c] : q[0] === 2 ? [-c, -s] : [s, -c];
  }

  function varpSin(x) { return varpCosSin(x)[1]; }    // varp.elementary.sin
  function varpCos(x) { return varpCosSin(x)[0]; }    // varp.elementary.cos

  // ---------------------------------------------------------------- the potential (eqs 4, 7, 42)
  function coefficients(C_a, l_a, C_r, l_r) {   // varp.potentials.slope_columns: (k_a, l_a, k_r, l_r)
    var onA = C_a !== 0.0, onR = C_r !== 0.0;
    var la = onA ? l_a : 1.0, lr = onR ? l_r : 1.0;
    return [onA ? C_a / la : 0.0, la, onR ? -C_r / lr : 0.0, lr];
  }

  function checkMagnitudes(s, names, where) {      // varp.potentials.check_magnitudes, for the slope's overflow
    [["Ca", "la", 0, 1], ["Cr", "lr", 2, 3]].forEach(function (c) {
      var C = s[c[0]], l = s[c[1]];
      if (C !== 0 && l > 0 && !(Math.abs(C / l) <= MAX_MAGNITUDE)) {
        throw new Error(where + names[c[2]] + " / " + names[c[3]] + " = " + pyRepr(C) + " / " + pyRepr(l) + " is beyond 1e+100: " +
                        "the slope of the potential would overflow");
      }
    });
  }

  function slope(d, k) {                          // varp.potentials.slope
    return k[0] * varpExp(-d / k[1]) + k[2] * varpExp(-d / k[3]);
  }

  // ---------------------------------------------------------------- the Kelly robot (eqs 5, 20-23, 29-32)
  // The sliders' sources (varp.explorers): Ca_T, la_T, Cr_T, lr_T set the target's; Cr_O, lr_O every
  // obstacle's (one value for all of them). Copies: the row is left as it is.
  function sliderSources(row, p) {
    var target = Object.assign({}, row.target), obstacles = row.obstacles.map(function (o) { return Object.assign({}, o); });
    ["Ca_T", "la_T", "Cr_T", "lr_T"].forEach(function (n) { if (n in p) { target[n.slice(0, 2)] = p[n]; } });
    ["Cr_O", "lr_O"].forEach(function (n) { if (n in p) { obstacles.forEach(function (o) { o[n.slice(0, 2)] = p[n]; }); } });
    return { target: target, obstacles: obstacles };
  }

  function kellyScene(row, p) {
    var own = sliderSources(row, p), target = own.target, obstacles = own.obstacles;
    var start = ["start_x" in p ? p.start_x : row.start[0], "start_y" in p ? p.start_y : row.start[1]];
    var sources = [target].concat(obstacles), where = "data/kelly_experiments.csv (experiment " + row.experiment + "): ";
    checkMagnitudes(target, ["Ca_T", "la_T", "Cr_T", "lr_T"], where);            // varp.kelly.setups.kelly_setup
    obstacles.forEach(function (o) { checkMagnitudes(o, ["Ca_O", "la_O", "Cr_O", "lr_O"], where); });
    sources.forEach(function (s, j) {      // varp.kelly.model.check_start
      if (s.Cr > 0 && start[0] === s.x && start[1] === s.y) {
        throw new Error("start (" + pyRepr(start[0]) + ", " + pyRepr(start[1]) + ") is inside obstacle sources[" + j +
                        "] (distance 0), where its repulsion has no direction");
      }
    });
    return { alpha: "alpha" in p ? p.alpha : row.alpha, start: start, target: target, obstacles: obstacles,
             terms: sources.map(function (s) { return [s.x, s.y, coefficients(s.Ca, s.la, s.Cr, s.lr)]; }) };
  }

  function kellyRun(row, p) {
    var scene = kellyScene(row, p), terms = scene.terms, alpha = scene.alpha, r = row.robot, h = row.h;
    var steps = Math.round(row.t_final / h), n, j;
    var cols = { t: new Float64Array(steps + 1), x: new Float64Array(steps + 1), y: new Float64Array(steps + 1),
                 u: new Float64Array(steps + 1), v: new Float64Array(steps + 1), theta: new Float64Array(steps + 1),
                 omega: new Float64Array(steps + 1), FR: new Float64Array(steps + 1), FL: new Float64Array(steps + 1) };
    var x = scene.start[0], y = scene.start[1], u = row.u0, v = row.v0, th = row.theta0, om = row.omega0;
    for (n = 0; n <= steps; n++) {
      var gx = 0.0, gy = 0.0;                              // grad V (eq 7), planar_gradient
      for (j = 0; j < terms.length; j++) {
        var dx = x - terms[j][0], dy = y - terms[j][1], d = Math.sqrt(dx * dx + dy * dy);
        if (d === 0.0) { continue; }
        var f = slope(d, terms[j][2]) / d;
        gx += f * dx;
        gy += f * dy;
      }
      var cs = varpCosSin(th), c = cs[0], s = cs[1];
      var F1 = -0.5 * gx, F2 = -0.5 * gy;                  // eqs 20-21
      var FR = 0.5 * alpha + (c - s) * F1 + (s + c) * F2;  // eq 22
      var FL = 0.5 * alpha + (c + s) * F1 + (s - c) * F2;  // eq 23
      cols.t[n] = n * h; cols.x[n] = x; cols.y[n] = y; cols.u[n] = u; cols.v[n] = v; cols.theta[n] = th;
      cols.omega[n] = om; cols.FR[n] = FR; cols.FL[n] = FL;
      if (n === steps) { break; }
      var push = FR + FL;                                  // eq 5, plant_rates
      var ru = (-r.mu * u + push * c) / r.m, rv = (-r.mu * v + push * s) / r.m;
      var rom = (-r.psi * om + (FR - FL) * r.r_f) / r.J;
      x = x + h * u; y = y + h * v; u = u + h * ru; v = v + h * rv; th = th + h * om; om = om + h * rom;   // eqs 29-32
      if (!isFinite(x + y + u + v + th + om)) {
        throw new Error("kelly.compiled.trajectory: the state is not finite at step " + (n + 1));
      }
    }
    for (n = 0; n <= steps; n++) {     // varp.kelly.model.wrap_angle: numpy's mod (C's fmod, plus 2 pi where
      var w = cols.theta[n] % TWO_PI;  // it is negative, +0 for a zero), and 2 pi itself to 0
      w = w < 0 ? w + TWO_PI : (w === 0 ? 0.0 : w);
      cols.theta[n] = w >= TWO_PI ? 0.0 : w;
    }
    return { columns: cols, scene: scene };
  }

  // ---------------------------------------------------------------- S^2 (eqs 42, 52, 53)
  function s2exp(x, v) {
    var t = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), c = Math.cos(t), sinc = t > 0.0 ? Math.sin(t) / t : 1.0;
    return [x[0] * c + v[0] * sinc, x[1] * c + v[1] * sinc, x[2] * c + v[2] * sinc];
  }

  function s2log(x, y) {
    var a0 = y[0] - x[0], a1 = y[1] - x[1], a2 = y[2] - x[2];
    var s = Math.sqrt(Math.pow(y[0] + x[0], 2) + Math.pow(y[1] + x[1], 2) + Math.pow(y[2] + x[2], 2));
    var p = x[0] * a0 + x[1] * a1 + x[2] * a2;
    var w0 = a0 - p * x[0], w1 = a1 - p * x[1], w2 = a2 - p * x[2];
    var nw = Math.sqrt(w0 * w0 + w1 * w1 + w2 * w2);
    if (nw === 0.0) { return [0.0, 0.0, 0.0]; }
    var g = 2.0 * Math.atan2(Math.sqrt(a0 * a0 + a1 * a1 + a2 * a2), s) / nw;
    return [g * w0, g * w1, g * w2];
  }

  function s2logChecked(x, y) {     // Sphere(2).log: refused for antipodal points
    var s = Math.sqrt(Math.pow(y[0] + x[0], 2) + Math.pow(y[1] + x[1], 2) + Math.pow(y[2] + x[2], 2));
    if (s < ANTIPODAL_TOL) {
      throw new Error("Sphere(2).log is undefined for antipodal points: x = " + pyList(x) + " and y = " + pyList(y) +
                      " have |x + y| = " + fmtG(s, 3) + " < 1e-06, so the geodesic joining them is not unique");
    }
    return s2log(x, y);
  }

  function s2transport(x, y, v) {
    var f = (y[0] * v[0] + y[1] * v[1] + y[2] * v[2]) / (1.0 + (x[0] * y[0] + x[1] * y[1] + x[2] * y[2]));
    return [v[0] - (x[0] + y[0]) * f, v[1] - (x[1] + y[1]) * f, v[2] - (x[2] + y[2]) * f];
  }

  function s2dist(x, y) {
    var a = [y[0] - x[0], y[1] - x[1], y[2] - x[2]], b = [y[0] + x[0], y[1] + x[1], y[2] + x[2]];
    return 2.0 * Math.atan2(Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), Math.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
  }

  function latlon(lat, lon) {                             // varp.manifolds.latlon_to_point
    var a = lat * (Math.PI / 180), b = lon * (Math.PI / 180);
    return [Math.cos(a) * Math.cos(b), Math.cos(a) * Math.sin(b), Math.sin(a)];
  }

  function aimed(x, q, speed, angleDeg) {                 // varp.manifolds.aimed_velocity on S^2
    var t = s2logChecked(x, q), n = Math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (n === 0.0) {
      throw new Error("target coincides with x = [" + x.map(pyRepr).join(", ") + "] (start 0): no direction to aim at");
    }
    var e = [t[0] / n, t[1] / n, t[2] / n], a = angleDeg * (Math.PI / 180);
    var k = [x[1] * e[2] - x[2] * e[1], x[2] * e[0] - x[0] * e[2], x[0] * e[1] - x[1] * e[0]];   // x cross e
    var ca = Math.cos(a), sa = Math.sin(a);
    return [speed * (ca * e[0] + sa * k[0]), speed * (ca * e[1] + sa * k[1]), speed * (ca * e[2] + sa * k[2])];
  }

  function sphereScene(row, p) {
    var own = sliderSources(row, p), target = own.target, obstacles = own.obstacles;
    var where = "data/sphere_experiments.csv (panel " + row.experiment + ")";
    checkMagnitudes(target, ["Ca_T", "la_T", "Cr_T", "lr_T"], where + ": ");     // varp.mvarp.setups.sphere_setup
    obstacles.forEach(function (o) { checkMagnitudes(o, ["Ca_O", "la_O", "Cr_O", "lr_O"], where + ": "); });
    var x0 = row.x0, v0 = row.v0, lat = "x0_lat" in p ? p.x0_lat : row.x0_lat, lon = "x0_lon" in p ? p.x0_lon : row.x0_lon;
    if ("x0_lat" in p || "x0_lon" in p || "aim0" in p) {
      x0 = "x0_lat" in p || "x0_lon" in p ? latlon(lat, lon) : x0;
      try {
        v0 = aimed(x0, target.q, row.speed0, "aim0" in p ? p.aim0 : row.aim0);
      } catch (err) {
        throw new Error(where + ": the target (target_lat, target_lon) = (" + pyRepr(row.target_lat) + ", " +
                        pyRepr(row.target_lon) + ") is antipodal to the start (x0_lat, x0_lon) = (" + pyRepr(lat) + ", " +
                        pyRepr(lon) + "): " + err.message);
      }
    }
    var alpha = "alpha" in p ? p.alpha : row.alpha, mu = "mu" in p ? p.mu : row.mu, h = row.h;
    if (h >= 2.0 / mu) {                                   // varp.mvarp.model.check_run
      throw new Error("h = " + pyRepr(h) + " is at or beyond the stability limit of eq 52 (and of the Heun step): the " +
                      "friction term alone makes the velocity grow unless h < 2/mu: " + fmtG(2.0 / mu, 4));
    }
    var sources = [target].concat(obstacles), pulls = [], F = alpha;
    sources.forEach(function (src, j) {                    // varp.mvarp.model.check_resolution
      [["Ca", "la"], ["Cr", "lr"]].forEach(function (c) {
        if (src[c[0]]) { pulls.push([Math.abs(src[c[0]]) / src[c[1]], j, c[0], src[c[0]], c[1], src[c[1]]]); }
      });
    });
    pulls.forEach(function (q) { F += q[0]; });
    var speed = Math.sqrt(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]);
    var contraction = Math.min(h * mu, 2.0 - h * mu), V = contraction > 0.0 ? Math.max(speed, h * F / contraction) : Infinity;
    if (h * V > MAX_SPHERE_STEP) {
      var top = pulls.reduce(function (a, b) { return (b[0] > a[0] || (b[0] === a[0] && b[1] > a[1])) ? b : a; }, pulls[0]);
      throw new Error("h = " + pyRepr(h) + " is too coarse for these forces on Sphere(2): the speed can reach max(|v0| = " +
                      fmtG(speed, 3) + ", h F/(1 - |1 - h mu|)) = " + fmtG(V, 3) + ", with F = alpha + sum C/l = " + fmtG(F, 3) +
                      " (alpha = " + pyRepr(alpha) + (top ? "; the largest pull is sources[" + top[1] + "] (" + top[2] + " = " +
                      pyRepr(top[3]) + ", " + top[4] + " = " + pyRepr(top[5]) + ")" : "") + "), so one step could span h V = " +
                      fmtG(h * V, 3) + " rad, more than 2.5 rad; use a smaller h, or a smaller alpha, C or speed");
    }
    sources.forEach(function (src, i) {                    // varp.mvarp.model.check_start
      try { s2logChecked(x0, src.q); } catch (err) {
        throw new Error("sources[" + i + "].position = " + pyList(src.q) + " cannot be reached from x0 = " + pyList(x0) +
                        ": " + err.message);
      }
      if (src.Cr > 0 && s2dist(x0, src.q) === 0.0) {
        throw new Error("x0 = " + pyList(x0) + " sits on obstacle sources[" + i + "] (distance 0), where its repulsion has " +
                        "no direction");
      }
    });
    return { alpha: alpha, mu: mu, x0: x0, v0: v0, target: target, obstacles: obstacles,
             terms: sources.map(function (s) { return [s.q, coefficients(s.Ca, s.la, s.Cr, s.lr)]; }) };
  }

  function sphereRun(row, p) {
    var scene = sphereScene(row, p), terms = scene.terms, alpha = scene.alpha, mu = scene.mu, h = row.h;
    var steps = row.steps, n, j, names = ["step", "t", "x1", "x2", "x3", "v1", "v2", "v3"], cols = {};
    names.forEach(function (k) { cols[k] = new Float64Array(steps + 1); });
    var x = scene.x0.slice(), v = scene.v0.slice(), damp = 1.0 - h * mu;
    for (n = 0; n <= steps; n++) {
      cols.step[n] = n; cols.t[n] = n * h;
      cols.x1[n] = x[0]; cols.x2[n] = x[1]; cols.x3[n] = x[2]; cols.v1[n] = v[0]; cols.v2[n] = v[1]; cols.v3[n] = v[2];
      if (n === steps) { break; }
      var f0 = 0.0, f1 = 0.0, f2 = 0.0;                    // eq 42
      for (j = 0; j < terms.length; j++) {
        var l = s2log(x, terms[j][0]), d = Math.sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        if (d === 0.0) { continue; }
        var k = slope(d, terms[j][1]) / d;
        f0 += k * l[0]; f1 += k * l[1]; f2 += k * l[2];
      }
      var speed = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      var u = speed > 0.0 ? [alpha * (v[0] / speed) + f0, alpha * (v[1] / speed) + f1, alpha * (v[2] / speed) + f2] : [f0, f1, f2];
      var y = s2exp(x, [h * v[0], h * v[1], h * v[2]]);    // eq 52
      v = s2transport(x, y, [damp * v[0] + h * u[0], damp * v[1] + h * u[1], damp * v[2] + h * u[2]]);
      x = y;
      if (!isFinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2])) {
        throw new Error("mvarp.compiled.trajectory: the state is not finite at step " + (n + 1));
      }
    }
    return { columns: cols, scene: scene };
  }

  // ---------------------------------------------------------------- parameters: checked as varp checks them
  function checked(spec, params) {
    var row = spec.rows[params.experiment || spec.experiment];
    if (!row) {
      throw new Error("experiment " + pyRepr(String(params.experiment)) + " is not in data/" + spec.table + "; known: " +
                      Object.keys(spec.rows).join(", "));
    }
    var out = {}, sliders = row.sliders.map(function (n) { return spec.sliders[n]; });
    Object.keys(params).forEach(function (name) {
      if (name === "experiment") { return; }
      var s = sliders.filter(function (x) { return x.name === name; })[0];
      if (!s) {
        throw new Error(pyRepr(name) + " is not a slider of the explorer; sliders: " +
                        sliders.map(function (x) { return x.name; }).join(", "));
      }
      out[name] = CHECKS[s.check](name + " (" + s.what + ")", params[name]);
    });
    return { row: row, values: out };
  }

  function run(spec, params) {
    var c = checked(spec, params || {});
    return (spec.model === "kelly" ? kellyRun : sphereRun)(c.row, c.values);
  }

  // ---------------------------------------------------------------- drawing (canvas 2D)
  var COLOURS = { path: "#c0392b", target: "#0072B2", obstacle: "#8B4513", FR: "#0072B2", FL: "#E69F00", grid: "#ddd" };

  function panel(canvas, box, xr, yr, title, xlabel, ylabel) {
    var g = canvas.getContext("2d"), W = canvas.width, H = canvas.height;
    var L = box[0] * W + 46, R = box[2] * W - 8, T = box[1] * H + 22, B = box[3] * H - 30;
    g.strokeStyle = "#888"; g.lineWidth = 1; g.strokeRect(L, T, R - L, B - T);
    g.fillStyle = "#222"; g.font = "15px sans-serif"; g.textAlign = "center";
    g.fillText(title, (L + R) / 2, T - 7);
    g.fillText(xlabel, (L + R) / 2, B + 26);
    g.save(); g.translate(L - 34, (T + B) / 2); g.rotate(-Math.PI / 2); g.fillText(ylabel, 0, 0); g.restore();
    g.font = "13px sans-serif";
    g.fillText(xr[0].toPrecision(3), L, B + 13); g.fillText(xr[1].toPrecision(3), R, B + 13);
    g.textAlign = "right"; g.fillText(yr[0].toPrecision(3), L - 3, B); g.fillText(yr[1].toPrecision(3), L - 3, T + 9);
    return { g: g, X: function (v) { return L + (v - xr[0]) / (xr[1] - xr[0]) * (R - L); },
             Y: function (v) { return B - (v - yr[0]) / (yr[1] - yr[0]) * (B - T); } };
  }

  function line(p, xs, ys, colour, every) {
    var g = p.g, k;
    g.strokeStyle = colour; g.lineWidth = 1.4; g.beginPath();
    for (k = 0; k < xs.length; k += every) { if (k === 0) { g.moveTo(p.X(xs[k]), p.Y(ys[k])); } else { g.lineTo(p.X(xs[k]), p.Y(ys[k])); } }
    g.lineTo(p.X(xs[xs.length - 1]), p.Y(ys[ys.length - 1]));
    g.stroke();
  }

  function range(arrays, pad) {
    var lo = Infinity, hi = -Infinity;
    arrays.forEach(function (a) { for (var k = 0; k < a.length; k++) { if (a[k] < lo) { lo = a[k]; } if (a[k] > hi) { hi = a[k]; } } });
    if (lo === hi) { lo -= 1; hi += 1; }
    var m = (hi - lo) * (pad || 0.05);
    return [lo - m, hi + m];
  }

  function drawKelly(canvas, out) {
    var c = out.columns, s = out.scene, g = canvas.getContext("2d"), every = Math.max(1, Math.floor(c.t.length / 3000));
    g.clearRect(0, 0, canvas.width, canvas.height);
    var xs = [c.x, [s.target.x]].concat(s.obstacles.map(function (o) { return [o.x]; }));
    var ys = [c.y, [s.target.y]].concat(s.obstacles.map(function (o) { return [o.y]; }));
    var xr = range(xs, 0.08), yr = range(ys, 0.08), span = Math.max(xr[1] - xr[0], yr[1] - yr[0]);
    var cx = (xr[0] + xr[1]) / 2, cy = (yr[0] + yr[1]) / 2;
    var p = panel(canvas, [0, 0, 0.45, 1], [cx - span / 2, cx + span / 2], [cy - span / 2, cy + span / 2],
                  "plan view", "x (m)", "y (m)");
    s.obstacles.forEach(function (o) {
      if (o.Cr > 0) {
        p.g.strokeStyle = COLOURS.obstacle; p.g.setLineDash([4, 3]); p.g.beginPath();
        p.g.arc(p.X(o.x), p.Y(o.y), Math.abs(p.X(o.x + o.lr) - p.X(o.x)), 0, TWO_PI); p.g.stroke(); p.g.setLineDash([]);
      }
      p.g.fillStyle = COLOURS.obstacle; p.g.fillRect(p.X(o.x) - 3, p.Y(o.y) - 3, 6, 6);
    });
    line(p, c.x, c.y, COLOURS.path, every);
    p.g.fillStyle = "#000"; p.g.beginPath(); p.g.arc(p.X(s.start[0]), p.Y(s.start[1]), 4, 0, TWO_PI); p.g.fill();
    p.g.fillStyle = COLOURS.target; p.g.beginPath(); p.g.arc(p.X(s.target.x), p.Y(s.target.y), 6, 0, TWO_PI); p.g.fill();
    var tr = [c.t[0], c.t[c.t.length - 1]];
    var q = panel(canvas, [0.45, 0, 1, 0.5], tr, range([c.FR, c.FL]), "fan thrusts (N): F_R blue, F_L orange", "t (s)", "N");
    line(q, c.t, c.FL, COLOURS.FL, every); line(q, c.t, c.FR, COLOURS.FR, every);
    var d = new Float64Array(c.t.length);
    for (var k = 0; k < d.length; k++) { d[k] = Math.sqrt(Math.pow(c.x[k] - s.target.x, 2) + Math.pow(c.y[k] - s.target.y, 2)); }
    var r = panel(canvas, [0.45, 0.5, 1, 1], tr, [0, range([d])[1]], "distance to the target", "t (s)", "m");
    line(r, c.t, d, COLOURS.path, every);
    return d;
  }

  function drawSphere(canvas, out) {
    var c = out.columns, s = out.scene, g = canvas.getContext("2d"), every = Math.max(1, Math.floor(c.t.length / 3000));
    g.clearRect(0, 0, canvas.width, canvas.height);
    // orthographic view from the midpoint of the start and the target
    var m = [s.x0[0] + s.target.q[0], s.x0[1] + s.target.q[1], s.x0[2] + s.target.q[2]];
    var nm = Math.sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) || 1;
    var z = [m[0] / nm, m[1] / nm, m[2] / nm], up = Math.abs(z[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
    var e1 = [up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2], up[0] * z[1] - up[1] * z[0]];
    var n1 = Math.sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]); e1 = [e1[0] / n1, e1[1] / n1, e1[2] / n1];
    var e2 = [z[1] * e1[2] - z[2] * e1[1], z[2] * e1[0] - z[0] * e1[2], z[0] * e1[1] - z[1] * e1[0]];
    function proj(x) { return [x[0] * e1[0] + x[1] * e1[1] + x[2] * e1[2], x[0] * e2[0] + x[1] * e2[1] + x[2] * e2[2],
                               x[0] * z[0] + x[1] * z[1] + x[2] * z[2]]; }
    var p = panel(canvas, [0, 0, 0.45, 1], [-1.05, 1.05], [-1.05, 1.05], "the sphere (front solid, back faded)", "", "");
    p.g.strokeStyle = "#999"; p.g.beginPath(); p.g.arc(p.X(0), p.Y(0), p.X(1) - p.X(0), 0, TWO_PI); p.g.stroke();
    var k, prev = null;
    for (k = 0; k < c.t.length; k += every) {
      var a = proj([c.x1[k], c.x2[k], c.x3[k]]);
      if (prev) {
        p.g.strokeStyle = a[2] >= 0 ? COLOURS.path : "rgba(192,57,43,0.25)"; p.g.lineWidth = 1.3;
        p.g.beginPath(); p.g.moveTo(p.X(prev[0]), p.Y(prev[1])); p.g.lineTo(p.X(a[0]), p.Y(a[1])); p.g.stroke();
      }
      prev = a;
    }
    s.obstacles.forEach(function (o) { var a = proj(o.q); p.g.fillStyle = a[2] >= 0 ? COLOURS.obstacle : "rgba(139,69,19,0.3)";
                                       p.g.fillRect(p.X(a[0]) - 3, p.Y(a[1]) - 3, 6, 6); });
    var a0 = proj(s.x0), aq = proj(s.target.q);
    p.g.fillStyle = "#000"; p.g.beginPath(); p.g.arc(p.X(a0[0]), p.Y(a0[1]), 4, 0, TWO_PI); p.g.fill();
    p.g.fillStyle = COLOURS.target; p.g.beginPath(); p.g.arc(p.X(aq[0]), p.Y(aq[1]), 6, 0, TWO_PI); p.g.fill();
    var d = new Float64Array(c.t.length);
    for (k = 0; k < d.length; k++) { d[k] = s2dist([c.x1[k], c.x2[k], c.x3[k]], s.target.q); }
    var tr = [c.t[0], c.t[c.t.length - 1]];
    var r = panel(canvas, [0.45, 0, 1, 1], tr, [0, range([d])[1]], "distance to the target (rad)", "t (s)", "rad");
    line(r, c.t, d, COLOURS.path, every);
    return d;
  }

  // ---------------------------------------------------------------- the page
  function summary(spec, d, out) {   // the explorers' summary line, in varp.explorers' words
    var radius = spec.arrival_radius, c = out.columns, t = c.t, s = out.scene, k, j, text, nearest = Infinity;
    for (k = 0; k < d.length; k++) { if (d[k] <= radius) { break; } }
    if (spec.model === "kelly") {
      text = k < d.length ? "reaches the target (within " + radius + " m) at t = " + t[k].toFixed(1) + " s"
                          : "does not reach the target (within " + radius + " m) in " + t[t.length - 1] + " s";
      s.obstacles.forEach(function (o) {
        for (j = 0; j < t.length; j++) { nearest = Math.min(nearest, Math.sqrt(Math.pow(c.x[j] - o.x, 2) + Math.pow(c.y[j] - o.y, 2))); }
      });
      return text + (s.obstacles.length ? "; nearest an obstacle: " + nearest.toFixed(2) + " m" : "");
    }
    text = (k < d.length ? "reaches the target (within " + radius + " rad) at step " + k
                         : "does not reach the target (within " + radius + " rad) in " + (d.length - 1) + " steps") +
           "; distance at the end: " + d[d.length - 1].toFixed(2) + " rad";
    s.obstacles.forEach(function (o) {
      for (j = 0; j < t.length; j++) { nearest = Math.min(nearest, s2dist([c.x1[j], c.x2[j], c.x3[j]], o.q)); }
    });
    return text + (s.obstacles.length ? "; nearest an obstacle: " + nearest.toFixed(2) + " rad" : "");
  }

  function setUp(root) {
    var spec = JSON.parse(document.getElementById(root.getAttribute("data-spec")).textContent);
    var canvas = root.querySelector("canvas"), message = root.querySelector(".explorer-message");
    var inputs = {}, values = {}, query = new URLSearchParams(window.location.search), drawn = false;
    // a link's values: every name is kept, and checked when the run is (an unknown one is refused by name)
    var texts = {};                // the link's own words, written back as they were given
    query.forEach(function (text, name) { values[name] = name === "experiment" ? text : pyFloat(text); texts[name] = text; });
    var experiment = typeof values.experiment === "string" && values.experiment in spec.rows ? values.experiment : spec.experiment;
    var row = spec.rows[experiment];
    row.sliders.forEach(function (name) {
      var s = spec.sliders[name], label = document.createElement("label"), input = document.createElement("input");
      var shown = document.createElement("output");
      input.type = "range"; input.min = s.low; input.max = s.high; input.step = s.step; input.name = s.name;
      input.value = row.values[name]; label.textContent = s.label + " "; label.appendChild(input); label.appendChild(shown);
      root.querySelector(".explorer-sliders").appendChild(label);
      inputs[name] = { input: input, shown: shown };
    });
    function show() {
      Object.keys(inputs).forEach(function (n) {
        var v = n in values ? values[n] : row.values[n];
        inputs[n].shown.textContent = typeof v === "number" ? String(v) : pyRepr(v);
        if (typeof v === "number" && isFinite(v)) { inputs[n].input.value = v; }
      });
    }
    function count(name) { root.setAttribute(name, String(Number(root.getAttribute(name) || 0) + 1)); }
    function redraw() {
      var started = performance.now(), params = Object.assign({ experiment: experiment }, values);
      show();
      try {
        var out = run(spec, params);
        var d = (spec.model === "kelly" ? drawKelly : drawSphere)(canvas, out);
        message.textContent = summary(spec, d, out);
        message.className = "explorer-message";
        drawn = true;
        count("data-redraws");
      } catch (err) {
        // the plot stays the last run varp accepted (the caption's, if none was yet), and says so
        var kept = drawn ? "the plot shows the last values it accepted" : "the plot shows the caption's values";
        if (!drawn) {
          (spec.model === "kelly" ? drawKelly : drawSphere)(canvas, run(spec, { experiment: spec.experiment }));
          drawn = true;
        }
        message.textContent = "varp refuses this value: " + err.message + " (" + kept + ")";
        message.className = "explorer-message explorer-refused";
        count("data-refusals");
      }
      var q = new URLSearchParams();
      Object.keys(values).forEach(function (n) { q.set(n, n in texts ? texts[n] : values[n]); });
      history.replaceState(null, "", window.location.pathname + (Object.keys(values).length ? "?" + q.toString() : ""));
      root.setAttribute("data-redraw-ms", (performance.now() - started).toFixed(2));
    }
    Object.keys(inputs).forEach(function (n) {
      inputs[n].input.addEventListener("input", function () {
        values[n] = Number(inputs[n].input.value);
        delete texts[n];
        redraw();
      });
    });
    root.querySelector(".explorer-reset").addEventListener("click", function () { values = {}; texts = {}; redraw(); });
    redraw();
  }

  function packed(f64) {         // a column's float64 bytes, base64: the tests' compact form
    var bytes = new Uint8Array(f64.buffer), text = "", k;
    for (k = 0; k < bytes.length; k += 0x8000) { text += String.fromCharCode.apply(null, bytes.subarray(k, k + 0x8000)); }
    return btoa(text);
  }

  window.varpExplorer = {
    // the run's columns as arrays, named as varp's tables; with {packed: true}, each as base64 float64 bytes
    run: function (params, options) {
      var root = document.querySelector(".varp-explorer");
      var spec = JSON.parse(document.getElementById(root.getAttribute("data-spec")).textContent);
      var out = run(spec, params || {}), cols = {};
      Object.keys(out.columns).forEach(function (k) {
        cols[k] = options && options.packed ? packed(out.columns[k]) : Array.from(out.columns[k]);
      });
      return cols;
    },
    pyRepr: pyRepr,
    // varp.elementary's twins and constants, for the tests that pin them
    elementary: { exp: varpExp, sin: varpSin, cos: varpCos, cos_sin: varpCosSin, constants: EL }
  };

  document.addEventListener("DOMContentLoaded", function () {
    Array.prototype.forEach.call(document.querySelectorAll(".varp-explorer"), setUp);
  });
}());
