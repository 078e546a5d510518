#include "eval/colorize_html.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/output.hpp"
#include "util/error.hpp"

namespace rfcorr::eval {

std::string default_three_js_path() {
  // An installed copy (cmake --install, pip install .) has no build folder: RFCORR_THREE_JS (which the Python
  // package sets to its own copy), then share/rfcorr beside the executable's bin/, then the build's copy.
  if (const char* env = std::getenv("RFCORR_THREE_JS"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "rfcorr" / "three.cjs";
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
#ifdef RFCORR_THREE_JS
  return RFCORR_THREE_JS;
#else
  return "";
#endif
}

namespace {

std::string base64(const void* data, size_t bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const uint32_t v = uint32_t(p[i]) << 16 | uint32_t(p[i + 1]) << 8 | p[i + 2];
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes) {
    uint32_t v = uint32_t(p[i]) << 16 | (i + 1 < bytes ? uint32_t(p[i + 1]) << 8 : 0);
    out += table[v >> 18];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string escape_html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Positions as float32 (what WebGL draws), faces as uint32, colours as bytes: base64 of little-endian arrays,
// which the page reads straight into typed arrays.
std::string shape_json(const mesh::TriMesh& m, const mesh::VertexColors& colors) {
  std::vector<float> V(size_t(m.V.size()));
  for (Eigen::Index i = 0; i < m.V.size(); ++i) V[size_t(i)] = float(m.V.data()[i]);
  std::vector<uint32_t> F(size_t(m.F.size()));
  for (Eigen::Index i = 0; i < m.F.size(); ++i) F[size_t(i)] = uint32_t(m.F.data()[i]);
  std::ostringstream o;
  o << "{\"n\":" << m.num_vertices() << ",\"V\":\"" << base64(V.data(), V.size() * 4) << "\",\"F\":\""
    << base64(F.data(), F.size() * 4) << "\",\"C\":\"" << base64(colors.data(), size_t(colors.size())) << "\"}";
  return o.str();
}

// The page's own code: two panes, each a WebGL renderer of one shape; drag turns both shapes together, the
// wheel zooms both, hovering marks a vertex and its image. "#hover=m" in the URL marks test vertex m at load
// (for a look without a mouse, and for the screenshot test).
const char* kViewerScript = R"JS(
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('rfcorr-data').textContent);
  function decode(s, Type) {
    const bin = atob(s), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const map = decode(data.map, Int32Array);
  const srgbToLinear = c => (c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4));
  const rotation = new THREE.Quaternion();
  const panes = {};
  function makePane(key) {
    const d = data[key], el = document.getElementById(key);
    const V = decode(d.V, Float32Array), F = decode(d.F, Uint32Array), C = decode(d.C, Uint8Array);
    // Centre on the bounding box and scale to unit radius, so both shapes fill their panes alike.
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < V.length; i++) { lo[i % 3] = Math.min(lo[i % 3], V[i]); hi[i % 3] = Math.max(hi[i % 3], V[i]); }
    const c = [0, 1, 2].map(k => (lo[k] + hi[k]) / 2);
    let r = 0;
    for (let i = 0; i < V.length; i += 3)
      r = Math.max(r, Math.hypot(V[i] - c[0], V[i + 1] - c[1], V[i + 2] - c[2]));
    // Seen along the axis of smallest extent, the larger-index one of the other two up (y-up and z-up files
    // alike stand upright); an odd permutation turns the depth axis round, so that nothing is mirrored.
    const ext = [0, 1, 2].map(k => hi[k] - lo[k]);
    const dz = ext.indexOf(Math.min(...ext)), [hx, vy] = [0, 1, 2].filter(k => k !== dz);
    const sign = dz === 1 ? -1 : 1;
    const P = new Float32Array(V.length);
    for (let i = 0; i < V.length; i += 3) {
      P[i] = (V[i + hx] - c[hx]) / (r || 1);
      P[i + 1] = (V[i + vy] - c[vy]) / (r || 1);
      P[i + 2] = sign * (V[i + dz] - c[dz]) / (r || 1);
    }
    const col = new Float32Array(C.length);
    for (let i = 0; i < C.length; i++) col[i] = srgbToLinear(C[i] / 255);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(P, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    g.setIndex(new THREE.BufferAttribute(F, 1));
    g.computeVertexNormals();
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide }));
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    const group = new THREE.Group();
    group.add(mesh);
    scene.add(group);
    const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    camera.position.set(0, 0, 3.4);
    scene.add(camera);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55 * Math.PI));
    const light = new THREE.DirectionalLight(0xffffff, 0.5 * Math.PI);
    light.position.set(0.3, 0.5, 1);
    camera.add(light);
    // Markers are drawn over the surface (no depth test), so that a vertex on the far side still shows.
    const marker = new THREE.Mesh(new THREE.SphereGeometry(0.022, 12, 8), new THREE.MeshBasicMaterial({ color: 0x000000, depthTest: false }));
    marker.visible = false;
    marker.renderOrder = 1;
    group.add(marker);
    const pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(0), 3));
    const points = new THREE.Points(pg, new THREE.PointsMaterial({ color: 0x000000, size: 5, sizeAttenuation: false, depthTest: false }));
    points.frustumCulled = false;  // an empty set has no bounding sphere
    points.renderOrder = 1;
    group.add(points);
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    el.appendChild(renderer.domElement);
    return { key, el, P, n: d.n, mesh, scene, group, camera, marker, points, renderer };
  }
  panes.test = makePane('test');
  panes.reference = makePane('reference');
  const info = document.getElementById('info');

  function resize() {
    for (const p of Object.values(panes)) {
      const w = p.el.clientWidth, h = p.el.clientHeight;
      p.renderer.setSize(w, h);
      p.camera.aspect = w / h;
      p.camera.updateProjectionMatrix();
    }
    render();
  }
  function render() {
    for (const p of Object.values(panes)) {
      p.group.quaternion.copy(rotation);
      p.renderer.render(p.scene, p.camera);
    }
  }
  function place(p, v) {
    p.marker.visible = v >= 0;
    if (v >= 0) p.marker.position.set(p.P[3 * v], p.P[3 * v + 1], p.P[3 * v + 2]);
  }
  function showPoints(p, list) {
    const a = new Float32Array(3 * list.length);
    list.forEach((v, i) => { a[3 * i] = p.P[3 * v]; a[3 * i + 1] = p.P[3 * v + 1]; a[3 * i + 2] = p.P[3 * v + 2]; });
    p.points.geometry.setAttribute('position', new THREE.BufferAttribute(a, 3));
  }
  function hoverTest(m) {
    place(panes.test, m);
    place(panes.reference, map[m]);
    showPoints(panes.test, []);
    info.textContent = 'test vertex ' + m + ' \u2192 reference vertex ' + map[m];
  }
  function hoverReference(r) {
    const pre = [];
    for (let m = 0; m < map.length; m++) if (map[m] === r) pre.push(m);
    place(panes.reference, r);
    place(panes.test, -1);
    showPoints(panes.test, pre.slice(0, 5000));
    info.textContent = 'reference vertex ' + r + ' \u2190 ' + pre.length + ' test vertices' +
      (pre.length ? ' (' + pre.slice(0, 8).join(', ') + (pre.length > 8 ? ', ...' : '') + ')' : '');
  }
  const raycaster = new THREE.Raycaster(), ndc = new THREE.Vector2();
  function pick(p, event) {
    const rect = p.renderer.domElement.getBoundingClientRect();
    ndc.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, p.camera);
    const hit = raycaster.intersectObject(p.mesh)[0];
    if (!hit) return -1;
    const local = p.mesh.worldToLocal(hit.point.clone());
    let best = -1, bestD = Infinity;
    for (const v of [hit.face.a, hit.face.b, hit.face.c]) {
      const d = Math.hypot(p.P[3 * v] - local.x, p.P[3 * v + 1] - local.y, p.P[3 * v + 2] - local.z);
      if (d < bestD) { bestD = d; best = v; }
    }
    return best;
  }
  function hoverAt(p, at) {
    const v = pick(p, at);
    if (v < 0) return -1;
    if (p.key === 'test') hoverTest(v); else hoverReference(v);
    render();
    return v;
  }
  let drag = null, pending = null;
  for (const p of Object.values(panes)) {
    const canvas = p.renderer.domElement;
    canvas.addEventListener('pointerdown', e => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener('pointerup', e => { drag = null; canvas.releasePointerCapture(e.pointerId); });
    canvas.addEventListener('pointermove', e => {
      if (drag) {
        const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
        drag = { x: e.clientX, y: e.clientY };
        const q = new THREE.Quaternion().setFromEuler(new THREE.Euler(dy * 0.01, dx * 0.01, 0, 'XYZ'));
        rotation.premultiply(q);
        render();
        return;
      }
      if (pending) return;
      const at = { clientX: e.clientX, clientY: e.clientY };
      pending = requestAnimationFrame(() => {
        pending = null;
        hoverAt(p, at);
      });
    });
    canvas.addEventListener('wheel', e => {
      e.preventDefault();
      for (const q of Object.values(panes)) q.camera.position.z = Math.min(20, Math.max(0.5, q.camera.position.z * Math.exp(e.deltaY * 0.001)));
      render();
    }, { passive: false });
  }
  window.addEventListener('resize', resize);
  const h = /hover=(\d+)/.exec(location.hash);
  if (h && +h[1] < map.length) hoverTest(+h[1]);
  resize();
  // For scripts and tests: hover at a point of the window, as the mouse would.
  window.rfcorrViewer = { ready: true, hoverTest, hoverReference, render,
    hoverAt: (key, x, y) => hoverAt(panes[key], { clientX: x, clientY: y }) };
})();
)JS";

}  // namespace

std::string viewer_page(const mesh::TriMesh& test, const mesh::TriMesh& reference, const std::vector<int>& map,
                        const ColoredPair& colors, const std::string& three_js, const std::string& title) {
  std::ostringstream o;
  const std::string t = escape_html(title);
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << t << "</title>\n<style>\n"
       "html,body{margin:0;height:100%;overflow:hidden;font:13px/1.4 sans-serif;background:#fff;color:#222}\n"
       "#panes{display:flex;height:100%}.pane{flex:1;position:relative;min-width:0}\n"
       ".pane canvas{display:block;width:100%;height:100%}\n"
       ".label{position:absolute;top:6px;left:10px;pointer-events:none;background:rgba(255,255,255,.8)}\n"
       "#info{position:fixed;bottom:8px;left:10px;background:rgba(255,255,255,.85);padding:2px 6px}\n"
       "</style></head><body>\n<div id=\"panes\"><div class=\"pane\" id=\"test\"><div class=\"label\"><b>test M</b> ("
    << test.num_vertices() << " vertices): each vertex in the colour of its image in R</div></div>"
    << "<div class=\"pane\" id=\"reference\"><div class=\"label\"><b>reference R</b> (" << reference.num_vertices()
    << " vertices): coloured by position (x, y, z &rarr; red, green, blue)</div></div></div>\n"
    << "<div id=\"info\">" << t << ". Drag to turn, wheel to zoom, hover a vertex to see its image.</div>\n"
    << "<script>/* three.js (MIT licence, https://threejs.org), inlined so that the page opens offline */\n"
       "var THREE = (function () { var exports = {}; var module = { exports: exports };\n"
    << three_js << "\n;return module.exports; })();\n</script>\n"
    << "<script id=\"rfcorr-data\" type=\"application/json\">{\"test\":" << shape_json(test, colors.test)
    << ",\"reference\":" << shape_json(reference, colors.reference) << ",\"map\":\""
    << base64(map.data(), map.size() * sizeof(int)) << "\"}</script>\n<script>" << kViewerScript << "</script>\n"
    << "</body></html>\n";
  return o.str();
}

void write_viewer_page(const std::string& path, const mesh::TriMesh& test, const mesh::TriMesh& reference,
                       const std::vector<int>& map, const std::string& title, const std::string& three_js_path) {
  const std::string js_path = three_js_path.empty() ? default_three_js_path() : three_js_path;
  if (js_path.empty())
    throw IoError(path + ": this build has no three.js for the viewer (run scripts/install-deps.sh, then cmake again)");
  std::ifstream js(js_path, std::ios::binary);
  if (!js) throw IoError(js_path + ": cannot read three.js for the viewer (run scripts/install-deps.sh, then cmake again)");
  std::stringstream source;
  source << js.rdbuf();
  const ColoredPair colors = colorize_pair(test, reference, map);
  const std::string page = viewer_page(test, reference, map, colors, source.str(), title);
  // Through the stage's output transaction: rfcorr-colorize renames the page with the PLY pair, and a failed
  // call leaves no page that looks finished.
  io::TextOutput out(path);
  out << page;
  out.commit();
}

}  // namespace rfcorr::eval
