// puppetry viewer — writes one self-contained index.html (inline JS + canvas, no network, no
// external files, no libraries) that plays the performer and the character side by side as 3D
// stick figures with the controller's mode / motion timeline (paper Sect. 3: DM / MC / HC) under
// them. Orbit with a mouse drag, zoom with the wheel, play / pause, scrub on the timeline.
//
// URL options (after '#', '&'-separated): t=SECONDS start time, paused, nofollow, speed=X,
// yaw=RAD pitch=RAD dist=METRES (camera; yaw 0 looks at a figure's front).
// The page writes its state into <div id="status"> ("ok ..." or "error: ...") for tests.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace puppetry {
namespace viewer {

/// A stick figure: joint names, parents (-1 for roots), optional body part per joint (BodyPart
/// index, -1 for none; used to highlight the parts the performer drives), and per-frame joint
/// positions in metres (+Y up).
struct Figure {
  std::string label;
  std::vector<std::string> joints;
  std::vector<int> parents;
  std::vector<int> parts;
  std::vector<std::vector<Eigen::Vector3d>> frames;
  std::string color = "#2f7fd8";
  bool follow = false;  ///< the camera follows this figure's first joint (when "follow" is on)
};

/// What the controller decided at one frame.
struct FrameLabel {
  std::string mode;        ///< "DM", "MC", "HC"
  std::string motion;      ///< motion name or "-"
  std::string user_parts;  ///< comma-separated body part names, "-" for none
};

/// A run of equal labels on a timeline row.
struct Band {
  double t0 = 0, t1 = 0;
  FrameLabel label;
};

struct TimelineRow {
  std::string name;
  std::vector<Band> bands;
};

struct ViewerData {
  std::string title = "puppetry";
  std::string subtitle;
  std::vector<double> times;         ///< per frame, seconds
  Figure performer, character;       ///< same frame count as times
  std::vector<FrameLabel> labels;    ///< per frame (the first timeline row, shown on the character)
  std::string labels_name = "controller";  ///< name of that row
  std::vector<TimelineRow> extra_rows;  ///< e.g. ground truth
  std::vector<std::string> body_parts;  ///< names, index = BodyPart
};

/// Merges per-frame labels into bands.
inline std::vector<Band> bands_of(const std::vector<double>& times, const std::vector<FrameLabel>& labels) {
  std::vector<Band> out;
  for (std::size_t k = 0; k < labels.size() && k < times.size(); ++k) {
    const double t1 = k + 1 < times.size() ? times[k + 1] : times[k] + (k ? times[k] - times[k - 1] : 1.0 / 30);
    const FrameLabel& l = labels[k];
    if (!out.empty() && out.back().label.mode == l.mode && out.back().label.motion == l.motion &&
        out.back().label.user_parts == l.user_parts)
      out.back().t1 = t1;
    else
      out.push_back({times[k], t1, l});
  }
  return out;
}

namespace detail {
inline std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "0";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  std::string s = b;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}
inline std::string str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') { o += '\\'; o += c; }
    else if (c == '<') o += "\\u003c";  // never close the <script> element
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}
inline std::string figure_json(const Figure& f) {
  std::string s = "{\"label\":" + str(f.label) + ",\"color\":" + str(f.color) + ",\"follow\":" + (f.follow ? "true" : "false") +
                  ",\"joints\":[";
  for (std::size_t j = 0; j < f.joints.size(); ++j) s += (j ? "," : "") + str(f.joints[j]);
  s += "],\"parents\":[";
  for (std::size_t j = 0; j < f.parents.size(); ++j) s += (j ? "," : "") + std::to_string(f.parents[j]);
  s += "],\"parts\":[";
  for (std::size_t j = 0; j < f.parts.size(); ++j) s += (j ? "," : "") + std::to_string(f.parts[j]);
  s += "],\"frames\":[";
  for (std::size_t k = 0; k < f.frames.size(); ++k) {
    s += k ? ",[" : "[";
    for (std::size_t j = 0; j < f.frames[k].size(); ++j)
      for (int c = 0; c < 3; ++c) s += ((j || c) ? "," : "") + num(f.frames[k][j][c]);
    s += "]";
  }
  return s + "]}";
}
inline std::string label_json(const FrameLabel& l) {
  return "[" + str(l.mode) + "," + str(l.motion) + "," + str(l.user_parts) + "]";
}
inline std::string bands_json(const std::vector<Band>& b) {
  std::string s = "[";
  for (std::size_t i = 0; i < b.size(); ++i)
    s += (i ? "," : "") + std::string("[") + num(b[i].t0) + "," + num(b[i].t1) + "," + label_json(b[i].label) + "]";
  return s + "]";
}
}  // namespace detail

/// The page's data block as JSON.
inline std::string viewer_json(const ViewerData& d) {
  using namespace detail;
  std::string s = "{\"title\":" + str(d.title) + ",\"subtitle\":" + str(d.subtitle) + ",\"times\":[";
  for (std::size_t k = 0; k < d.times.size(); ++k) s += (k ? "," : "") + num(d.times[k], 4);
  s += "],\"performer\":" + figure_json(d.performer) + ",\"character\":" + figure_json(d.character) + ",\"labels\":[";
  for (std::size_t k = 0; k < d.labels.size(); ++k) s += (k ? "," : "") + label_json(d.labels[k]);
  s += "],\"rows\":[{\"name\":" + str(d.labels_name) + ",\"bands\":" + bands_json(bands_of(d.times, d.labels)) + "}";
  for (const auto& r : d.extra_rows) s += ",{\"name\":" + str(r.name) + ",\"bands\":" + bands_json(r.bands) + "}";
  s += "],\"body_parts\":[";
  for (std::size_t p = 0; p < d.body_parts.size(); ++p) s += (p ? "," : "") + str(d.body_parts[p]);
  return s + "]}";
}

/// The viewer page's HTML/CSS/JS around the data block.
inline const char* viewer_page_head() {
  return R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>puppetry viewer</title>
<style>
html,body{margin:0;height:100%;background:#f4f5f7;font:13px/1.3 system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;color:#222;overflow:hidden}
#top{position:absolute;left:0;right:0;top:0;height:34px;display:flex;white-space:nowrap;overflow:hidden;align-items:center;gap:10px;padding:0 10px;background:#fff;border-bottom:1px solid #ddd}
#top b{font-size:14px}#top .sub{color:#666}
#top button{font:inherit;padding:3px 10px}
#view{position:absolute;left:0;top:35px;width:100%;height:calc(100% - 155px);display:block;cursor:grab}
#tl{position:absolute;left:0;bottom:0;width:100%;height:120px;display:block;background:#fff;border-top:1px solid #ddd;cursor:pointer}
#status{position:absolute;right:10px;bottom:30px;color:#aaa;font-size:10px}
.sp{flex:1}
</style></head><body>
<div id="top"><b id="title">puppetry</b><span class="sub" id="subtitle"></span><span class="sp"></span>
<button id="play">Pause</button>
<label>speed <select id="speed"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option></select></label>
<label><input type="checkbox" id="follow" checked> camera follows</label>
<span id="clock">0.00 s</span></div>
<canvas id="view"></canvas><canvas id="tl"></canvas><div id="status">loading</div>
<script id="data" type="application/json">)HTML";
}

inline const char* viewer_page_tail() {
  return R"HTML(</script>
<script>
"use strict";
var statusEl = document.getElementById("status");
window.onerror = function (msg, src, line) { statusEl.textContent = "error: " + msg + " (line " + line + ")"; };
(function () {
  var D = JSON.parse(document.getElementById("data").textContent);
  var T = D.times, N = T.length;
  [D.performer, D.character].forEach(function (fig) {
    var sx = 0, sz = 0, n = 0;
    for (var k = 0; k < fig.frames.length; ++k) { sx += fig.frames[k][0]; sz += fig.frames[k][2]; ++n; }
    fig.home = n ? [sx / n, 0, sz / n] : [0, 0, 0];
  });
  var MODE_COL = { DM: "#d9534f", MC: "#3b7dd8", HC: "#8e44ad" };
  var view = document.getElementById("view"), tl = document.getElementById("tl");
  var vc = view.getContext("2d"), tc = tl.getContext("2d");
  document.getElementById("title").textContent = D.title;
  document.getElementById("subtitle").textContent = D.subtitle;
  var opts = {};
  location.hash.replace(/^#/, "").split("&").forEach(function (kv) { if (kv) { var p = kv.split("="); opts[p[0]] = p.length > 1 ? p[1] : true; } });
  var t = opts.t ? parseFloat(opts.t) || 0 : (N ? T[0] : 0);
  var playing = !opts.paused, speed = opts.speed ? parseFloat(opts.speed) || 1 : 1;
  var followBox = document.getElementById("follow");
  if (opts.nofollow) followBox.checked = false;
  var yaw = opts.yaw ? parseFloat(opts.yaw) || 0 : 0.5, pitch = opts.pitch ? parseFloat(opts.pitch) || 0 : 0.22, dist = opts.dist ? parseFloat(opts.dist) || 3.9 : 3.9;
  var t0 = N ? T[0] : 0, t1 = N ? T[N - 1] : 1;
  var playBtn = document.getElementById("play");
  function setPlaying(p) { playing = p; playBtn.textContent = p ? "Pause" : "Play"; }
  setPlaying(playing);
  playBtn.onclick = function () { if (!playing && t >= t1) t = t0; setPlaying(!playing); };
  var speedSel = document.getElementById("speed");
  speedSel.value = String(speed);
  speedSel.onchange = function () { speed = parseFloat(speedSel.value) || 1; };
  function frameAt(time) {
    var lo = 0, hi = N - 1;
    if (N === 0) return 0;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (T[mid] <= time) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function jointPos(fig, k, j) { var f = fig.frames[k]; return [f[3 * j], f[3 * j + 1], f[3 * j + 2]]; }
  function resize() {
    var dpr = window.devicePixelRatio || 1;
    [view, tl].forEach(function (c) { c.width = Math.max(1, c.clientWidth * dpr); c.height = Math.max(1, c.clientHeight * dpr); });
    vc.setTransform(dpr, 0, 0, dpr, 0, 0); tc.setTransform(dpr, 0, 0, dpr, 0, 0);
  }
  window.addEventListener("resize", function () { resize(); draw(); });
  // --- camera -----------------------------------------------------------------------------
  function camera(target, w, h) {
    var cp = Math.cos(pitch), eye = [target[0] + dist * cp * Math.sin(yaw), target[1] + dist * Math.sin(pitch), target[2] + dist * cp * Math.cos(yaw)];
    var f = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]], fl = Math.hypot(f[0], f[1], f[2]);
    f = [f[0] / fl, f[1] / fl, f[2] / fl];
    var rl = Math.hypot(f[0], f[2]) || 1, r = [-f[2] / rl, 0, f[0] / rl];  // right = forward x up
    var u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    var foc = 0.9 * Math.min(w, h * 1.2);
    var proj = function (p) {
      var d = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
      var z = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
      if (z < 0.05) return null;
      return [w / 2 + foc * (d[0] * r[0] + d[1] * r[1] + d[2] * r[2]) / z, h * 0.58 - foc * (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / z, z];
    };
    proj.foc = foc;
    return proj;
  }
  function line(ctx, a, b) { if (a && b) { ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); } }
  function drawPanel(fig, k, x0, w, h, label, lab) {
    var ctx = vc;
    ctx.save(); ctx.beginPath(); ctx.rect(x0, 0, w, h); ctx.clip(); ctx.translate(x0, 0);
    ctx.fillStyle = "#fbfbfc"; ctx.fillRect(0, 0, w, h);
    var root = N ? jointPos(fig, k, 0) : [0, 1, 0];
    // Followed figures keep their root in view; others (and all with "camera follows" off) are
    // framed around the mean of their root over the whole take.
    var target = fig.follow && followBox.checked ? [root[0], 0.9, root[2]] : [fig.home[0], 0.9, fig.home[2]];
    var P = camera(target, w, h);
    // Floor grid, snapped to the world so travel is visible.
    var R = Math.max(6, Math.ceil(dist * 1.6)), sp = R > 12 ? 1 : 0.5;
    var gx = Math.round(target[0] / sp) * sp, gz = Math.round(target[2] / sp) * sp;
    ctx.lineWidth = 1;
    for (var i = -R; i <= R; i += sp) {
      ctx.strokeStyle = (Math.round(gx + i) % 2 === 0 && Math.abs(gx + i - Math.round(gx + i)) < 1e-6) ? "#c3c8d0" : "#e2e5e9";
      line(ctx, P([gx + i, 0, gz - R]), P([gx + i, 0, gz + R]));
      ctx.strokeStyle = (Math.round(gz + i) % 2 === 0 && Math.abs(gz + i - Math.round(gz + i)) < 1e-6) ? "#c3c8d0" : "#e2e5e9";
      line(ctx, P([gx - R, 0, gz + i]), P([gx + R, 0, gz + i]));
    }
    // World axes at the origin (x red, z blue).
    ctx.lineWidth = 2; ctx.strokeStyle = "#e08080"; line(ctx, P([0, 0, 0]), P([0.5, 0, 0]));
    ctx.strokeStyle = "#8080e0"; line(ctx, P([0, 0, 0]), P([0, 0, 0.5]));
    if (N) {
      var user = (lab && lab[2] && lab[2] !== "-") ? lab[2].split(",") : [];
      var pts = [], j, nj = fig.joints.length;
      // Root trail (last 3 s) on the floor.
      ctx.strokeStyle = "rgba(120,120,120,0.5)"; ctx.lineWidth = 1.5; ctx.beginPath();
      var kk0 = frameAt(T[k] - 3), first = true;
      for (var kk = kk0; kk <= k; kk += 2) { var q = jointPos(fig, kk, 0), s = P([q[0], 0, q[2]]); if (!s) continue; if (first) ctx.moveTo(s[0], s[1]); else ctx.lineTo(s[0], s[1]); first = false; }
      ctx.stroke();
      // Shadow.
      ctx.fillStyle = "rgba(0,0,0,0.08)";
      for (j = 0; j < nj; ++j) { var pj = jointPos(fig, k, j), sh = P([pj[0], 0, pj[2]]); if (sh) { ctx.beginPath(); ctx.arc(sh[0], sh[1], 3, 0, 6.283); ctx.fill(); } }
      for (j = 0; j < nj; ++j) pts.push(P(jointPos(fig, k, j)));
      // Bones, far ones first.
      var order = [];
      for (j = 0; j < nj; ++j) if (fig.parents[j] >= 0) order.push(j);
      order.sort(function (a, b) { var za = pts[a] ? pts[a][2] : 0, zb = pts[b] ? pts[b][2] : 0; return zb - za; });
      ctx.lineCap = "round";
      order.forEach(function (j) {
        var part = fig.parts.length ? fig.parts[j] : -1;
        var driven = part >= 0 && user.indexOf(D.body_parts[part]) >= 0;
        ctx.strokeStyle = driven ? "#16a34a" : fig.color;
        ctx.lineWidth = driven ? 5 : 4;
        line(ctx, pts[fig.parents[j]], pts[j]);
      });
      ctx.fillStyle = "#333";
      for (j = 0; j < nj; ++j) if (pts[j]) { ctx.beginPath(); ctx.arc(pts[j][0], pts[j][1], 2.2, 0, 6.283); ctx.fill(); }
      var hi = fig.joints.indexOf("head");
      if (hi >= 0 && pts[hi]) { ctx.strokeStyle = fig.color; ctx.lineWidth = 2.5; ctx.beginPath(); ctx.arc(pts[hi][0], pts[hi][1], Math.max(3, P.foc * 0.095 / pts[hi][2]), 0, 6.283); ctx.stroke(); }
    }
    ctx.fillStyle = "#222"; ctx.font = "bold 14px system-ui,sans-serif"; ctx.fillText(label, 12, 22);
    if (lab) {
      ctx.font = "13px system-ui,sans-serif";
      ctx.fillStyle = MODE_COL[lab[0]] || "#555";
      var txt = lab[0] + (lab[1] && lab[1] !== "-" ? "  " + lab[1] : "") + (lab[0] === "HC" && lab[2] !== "-" ? "  (performer: " + lab[2] + ")" : "");
      ctx.fillText(txt, 12, 42);
    }
    ctx.restore();
    ctx.strokeStyle = "#ddd"; ctx.lineWidth = 1; ctx.strokeRect(x0 + 0.5, 0.5, w - 1, h - 1);
  }
  // --- timeline ---------------------------------------------------------------------------
  var TL_L = 110, TL_R = 14;
  function tx(time, w) { return TL_L + (w - TL_L - TL_R) * (time - t0) / Math.max(1e-9, t1 - t0); }
  function drawTimeline() {
    var w = tl.clientWidth, h = tl.clientHeight, ctx = tc;
    ctx.clearRect(0, 0, w, h); ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
    var rows = D.rows, rh = Math.min(34, (h - 34) / Math.max(1, rows.length));
    ctx.font = "11px system-ui,sans-serif"; ctx.textBaseline = "middle";
    rows.forEach(function (row, ri) {
      var y = 8 + ri * (rh + 4);
      ctx.fillStyle = "#444"; ctx.fillText(row.name, 8, y + rh / 2);
      row.bands.forEach(function (b) {
        var a = tx(b[0], w), e = tx(b[1], w), l = b[2];
        ctx.fillStyle = MODE_COL[l[0]] || "#999"; ctx.globalAlpha = l[0] === "MC" ? 0.75 : 0.85;
        ctx.fillRect(a, y, Math.max(1, e - a), rh); ctx.globalAlpha = 1;
        var name = l[0] + (l[1] !== "-" ? " " + l[1] : "") + (l[0] === "HC" ? " +" + l[2] : "");
        if (e - a > 30) { ctx.save(); ctx.beginPath(); ctx.rect(a, y, e - a, rh); ctx.clip(); ctx.fillStyle = "#fff"; ctx.fillText(name, a + 4, y + rh / 2); ctx.restore(); }
      });
    });
    // Time axis.
    var ay = h - 18; ctx.strokeStyle = "#bbb"; ctx.beginPath(); ctx.moveTo(TL_L, ay); ctx.lineTo(w - TL_R, ay); ctx.stroke();
    ctx.fillStyle = "#666"; var step = (t1 - t0) > 120 ? 20 : (t1 - t0) > 40 ? 5 : 1;
    for (var s = Math.ceil(t0 / step) * step; s <= t1; s += step) { var x = tx(s, w); ctx.fillRect(x, ay, 1, 4); if (s % (step * 2) === 0 || step >= 5) ctx.fillText(s + " s", x - 8, ay + 10); }
    // Legend.
    var lx = 8; [["MC", "motion controller"], ["HC", "hybrid"], ["DM", "direct manipulation"]].forEach(function (m) {
      ctx.fillStyle = MODE_COL[m[0]]; ctx.fillRect(lx, h - 34, 10, 10); ctx.fillStyle = "#444"; ctx.fillText(m[0], lx + 13, h - 29); lx += 36; });
    // Cursor.
    var cx = tx(t, w); ctx.fillStyle = "#111"; ctx.fillRect(cx - 1, 2, 2, h - 22);
  }
  function draw() {
    var w = view.clientWidth, h = view.clientHeight;
    vc.clearRect(0, 0, w, h);
    var k = frameAt(t), lab = D.labels[k];
    drawPanel(D.performer, k, 0, Math.floor(w / 2), h, D.performer.label, null);
    drawPanel(D.character, k, Math.floor(w / 2), w - Math.floor(w / 2), h, D.character.label, lab);
    drawTimeline();
    document.getElementById("clock").textContent = t.toFixed(2) + " / " + t1.toFixed(2) + " s";
  }
  // --- interaction ------------------------------------------------------------------------
  var drag = null;
  view.addEventListener("mousedown", function (e) { drag = [e.clientX, e.clientY, yaw, pitch]; view.style.cursor = "grabbing"; });
  window.addEventListener("mouseup", function () { drag = null; scrub = false; view.style.cursor = "grab"; });
  window.addEventListener("mousemove", function (e) {
    if (drag) { yaw = drag[2] - (e.clientX - drag[0]) * 0.008; pitch = Math.max(-0.1, Math.min(1.45, drag[3] + (e.clientY - drag[1]) * 0.006)); draw(); }
    if (scrub) scrubTo(e);
  });
  view.addEventListener("wheel", function (e) { e.preventDefault(); dist = Math.max(1.2, Math.min(25, dist * Math.exp(e.deltaY * 0.001))); draw(); }, { passive: false });
  var scrub = false;
  function scrubTo(e) { var r = tl.getBoundingClientRect(), w = r.width; t = Math.max(t0, Math.min(t1, t0 + (e.clientX - r.left - TL_L) / (w - TL_L - TL_R) * (t1 - t0))); draw(); }
  tl.addEventListener("mousedown", function (e) { scrub = true; scrubTo(e); });
  window.addEventListener("keydown", function (e) { if (e.key === " ") { e.preventDefault(); playBtn.onclick(); } });
  followBox.onchange = draw;
  var last = null;
  function tick(now) {
    if (last !== null && playing) { t += (now - last) / 1000 * speed; if (t >= t1) { t = t1; setPlaying(false); } draw(); }
    last = now; requestAnimationFrame(tick);
  }
  resize(); draw();
  statusEl.textContent = "ok frames=" + N + " performer_joints=" + D.performer.joints.length + " character_joints=" + D.character.joints.length;
  requestAnimationFrame(tick);
})();
</script></body></html>
)HTML";
}

/// The whole page.
inline std::string viewer_html(const ViewerData& d) {
  std::string s = viewer_page_head();
  s += viewer_json(d);
  s += viewer_page_tail();
  return s;
}

/// Writes the page to `path`; throws std::runtime_error when it cannot.
inline void write_viewer_html(const std::string& path, const ViewerData& d) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("viewer: cannot write " + path);
  const std::string s = viewer_html(d);
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
  if (!f) throw std::runtime_error("viewer: write failed for " + path);
}

}  // namespace viewer
}  // namespace puppetry
