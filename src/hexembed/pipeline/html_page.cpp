#include "hexembed/pipeline/html_page.hpp"

namespace hexembed {

std::string_view html_report_style() {
  return R"css(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0; color: #222; background: #fff; }
header { padding: 12px 20px; background: #23364d; color: #fff; }
header h1 { margin: 0; font-size: 20px; font-weight: 600; }
header p { margin: 4px 0 0; font-size: 14px; opacity: 0.85; }
main { padding: 12px 20px; }
section { margin-bottom: 22px; }
h2 { font-size: 17px; border-bottom: 1px solid #ccd; padding-bottom: 3px; }
.verdict-ok { color: #17692b; font-weight: 600; }
.verdict-failed { color: #a11; font-weight: 600; }
.columns { display: flex; flex-wrap: wrap; gap: 20px; align-items: flex-start; }
#view { width: 760px; height: 520px; border: 1px solid #bbc; background: #f4f4f4; position: relative; }
#view canvas { display: block; }
#view-status { position: absolute; left: 8px; top: 6px; font-size: 12px; color: #555; pointer-events: none; }
.controls { margin: 6px 0; font-size: 14px; }
.controls label { margin-right: 14px; }
#legend { height: 14px; width: 300px; display: inline-block; vertical-align: middle; border: 1px solid #999; }
.legend-box { font-size: 12px; margin-top: 4px; }
table { border-collapse: collapse; font-size: 13px; }
th, td { border: 1px solid #dde; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eef1f6; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.swatch { display: inline-block; width: 12px; height: 12px; border: 1px solid #666; vertical-align: middle; margin-right: 4px; }
dl.summary { display: grid; grid-template-columns: max-content auto; gap: 2px 14px; font-size: 14px; margin: 0; }
dl.summary dt { font-weight: 600; }
dl.summary dd { margin: 0; }
ol.findings { font-size: 14px; padding-left: 0; list-style: none; }
ol.findings li { padding: 3px 6px; cursor: pointer; border-left: 4px solid transparent; }
ol.findings li:hover { background: #f3f3f8; }
ol.findings li.selected { border-left-color: #e0a000; background: #fff7dd; }
.marker-no { display: inline-block; min-width: 26px; font-weight: 700; color: #b00; }
.muted { color: #777; }
.entity-table { max-height: 520px; overflow: auto; display: inline-block; }
)css";
}

std::string_view html_report_script() {
  return R"js(
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('hexembed-data').textContent);

  // Scaled Jacobian -> colour: inverted (<= 0) dark red, then red, orange, yellow, green, blue at 1.
  var stops = [[0.0, [0.85, 0.10, 0.10]], [0.2, [0.96, 0.45, 0.10]], [0.4, [0.98, 0.85, 0.20]],
               [0.7, [0.35, 0.75, 0.30]], [1.0, [0.20, 0.45, 0.85]]];
  function sjColour(v) {
    if (v === null || v === undefined || isNaN(v)) return [0.6, 0.6, 0.6];
    if (v <= 0) return [0.45, 0.0, 0.0];
    for (var i = 1; i < stops.length; i++) {
      if (v <= stops[i][0]) {
        var a = stops[i - 1], b = stops[i], t = (v - a[0]) / (b[0] - a[0]);
        return [a[1][0] + t * (b[1][0] - a[1][0]), a[1][1] + t * (b[1][1] - a[1][1]), a[1][2] + t * (b[1][2] - a[1][2])];
      }
    }
    return stops[stops.length - 1][1];
  }
  function css(c) { return 'rgb(' + Math.round(255 * c[0]) + ',' + Math.round(255 * c[1]) + ',' + Math.round(255 * c[2]) + ')'; }

  function legend() {
    var parts = [];
    for (var i = 0; i <= 10; i++) parts.push(css(sjColour(i === 0 ? 0.001 : i / 10)) + ' ' + (10 * i) + '%');
    document.getElementById('legend').style.background = 'linear-gradient(to right, ' + parts.join(', ') + ')';
  }

  function histogram() {
    var h = data.histogram;
    new Chart(document.getElementById('histogram'), {
      type: 'bar',
      data: { labels: h.labels, datasets: [{ label: 'hexes', data: h.counts,
              backgroundColor: h.centres.map(function (c) { return css(sjColour(c)); }) }] },
      options: { animation: false, responsive: false,
                 plugins: { legend: { display: false } },
                 scales: { x: { title: { display: true, text: 'scaled Jacobian' } },
                           y: { type: 'logarithmic', title: { display: true, text: 'hexes (log scale)' } } } }
    });
  }

  function view() {
    var box = document.getElementById('view');
    var status = document.getElementById('view-status');
    var width = box.clientWidth, height = box.clientHeight;
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height);
    renderer.setClearColor(0xf4f4f4, 1);
    box.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    var setAttr = function (g, name, a) { if (g.setAttribute) g.setAttribute(name, a); else g.addAttribute(name, a); };

    var n = data.nodes, q = data.quads, nq = q.length / 4;
    var tri = [0, 1, 2, 0, 2, 3];
    var pos = new Float32Array(nq * 18), col = new Float32Array(nq * 18), edges = new Float32Array(nq * 24);
    for (var i = 0; i < nq; i++) {
      for (var k = 0; k < 6; k++) {
        var v = q[4 * i + tri[k]];
        pos[18 * i + 3 * k] = n[3 * v]; pos[18 * i + 3 * k + 1] = n[3 * v + 1]; pos[18 * i + 3 * k + 2] = n[3 * v + 2];
      }
      for (var e = 0; e < 4; e++) {
        var a = q[4 * i + e], b = q[4 * i + (e + 1) % 4];
        edges.set([n[3 * a], n[3 * a + 1], n[3 * a + 2], n[3 * b], n[3 * b + 1], n[3 * b + 2]], 24 * i + 6 * e);
      }
    }
    var faces = new THREE.BufferGeometry();
    setAttr(faces, 'position', new THREE.BufferAttribute(pos, 3));
    var colours = new THREE.BufferAttribute(col, 3);
    setAttr(faces, 'color', colours);
    faces.computeVertexNormals();
    var vertexColors = THREE.VertexColors !== undefined ? THREE.VertexColors : true;
    scene.add(new THREE.Mesh(faces, new THREE.MeshLambertMaterial({ vertexColors: vertexColors, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 })));
    var edgeGeometry = new THREE.BufferGeometry();
    setAttr(edgeGeometry, 'position', new THREE.BufferAttribute(edges, 3));
    scene.add(new THREE.LineSegments(edgeGeometry, new THREE.LineBasicMaterial({ color: 0x303030, transparent: true, opacity: 0.3 })));

    var l = data.lines, curves = new Float32Array(l.length * 3);
    for (var j = 0; j < l.length; j++) { curves[3 * j] = n[3 * l[j]]; curves[3 * j + 1] = n[3 * l[j] + 1]; curves[3 * j + 2] = n[3 * l[j] + 2]; }
    var curveGeometry = new THREE.BufferGeometry();
    setAttr(curveGeometry, 'position', new THREE.BufferAttribute(curves, 3));
    scene.add(new THREE.LineSegments(curveGeometry, new THREE.LineBasicMaterial({ color: 0x000000 })));

    faces.computeBoundingSphere();
    var centre = faces.boundingSphere ? faces.boundingSphere.center.clone() : new THREE.Vector3();
    var radius = faces.boundingSphere && faces.boundingSphere.radius > 0 ? faces.boundingSphere.radius : 1;

    // Markers: a sphere per finding, its number beside it.
    var markers = [], markerRadius = Math.max(0.6 * data.cell_size, 0.012 * radius);
    data.markers.forEach(function (m) {
      var sphere = new THREE.Mesh(new THREE.SphereGeometry(markerRadius, 16, 12), new THREE.MeshBasicMaterial({ color: 0xd01010 }));
      sphere.position.set(m.where[0], m.where[1], m.where[2]);
      scene.add(sphere);
      var canvas = document.createElement('canvas');
      canvas.width = 64; canvas.height = 32;
      var g = canvas.getContext('2d');
      g.font = 'bold 22px sans-serif'; g.fillStyle = '#b00000'; g.textBaseline = 'middle';
      g.fillText('#' + m.number, 4, 16);
      var label = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
      label.scale.set(4 * markerRadius, 2 * markerRadius, 1);
      label.position.set(m.where[0] + 2.2 * markerRadius, m.where[1] + 1.2 * markerRadius, m.where[2]);
      scene.add(label);
      markers.push(sphere);
    });

    var camera = new THREE.PerspectiveCamera(35, width / height, radius / 100, radius * 100);
    camera.position.set(centre.x + 1.7 * radius, centre.y - 2.2 * radius, centre.z + 1.5 * radius);
    camera.up.set(0, 0, 1);
    camera.lookAt(centre);
    scene.add(camera);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var light = new THREE.DirectionalLight(0xffffff, 0.6);
    light.position.set(0.3, 0.6, 1);
    camera.add(light);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    function render() { renderer.render(scene, camera); }
    controls.addEventListener('change', render);
    controls.update();

    function paint(mode) {
      var surfaceColours = data.surface_colours.map(function (c) { var t = new THREE.Color(c); return [t.r, t.g, t.b]; });
      for (var i = 0; i < nq; i++) {
        var c = mode === 'sj' ? sjColour(data.quad_sj[i]) : surfaceColours[data.quad_surface[i]] || [0.6, 0.6, 0.6];
        for (var k = 0; k < 6; k++) col.set(c, 18 * i + 3 * k);
      }
      colours.needsUpdate = true;
      document.getElementById('legend-sj').style.display = mode === 'sj' ? '' : 'none';
      document.getElementById('legend-surface').style.display = mode === 'sj' ? 'none' : '';
      render();
    }
    Array.prototype.forEach.call(document.querySelectorAll('input[name=colour]'), function (input) {
      input.addEventListener('change', function () { paint(input.value); });
    });

    Array.prototype.forEach.call(document.querySelectorAll('[data-marker]'), function (item) {
      item.addEventListener('click', function () {
        var k = Number(item.getAttribute('data-marker')) - 1;
        Array.prototype.forEach.call(document.querySelectorAll('[data-marker]'), function (o) { o.classList.remove('selected'); });
        item.classList.add('selected');
        markers.forEach(function (s, i) { s.material.color.set(i === k ? 0xffb000 : 0xd01010); s.scale.setScalar(i === k ? 1.8 : 1); });
        if (markers[k]) { controls.target.copy(markers[k].position); controls.update(); }
        render();
        document.getElementById('view').scrollIntoView({ block: 'nearest' });
      });
    });

    paint('surface');
    status.textContent = nq + ' quads, ' + (l.length / 2) + ' curve edges, ' + markers.length + ' markers';
    document.documentElement.dataset.view = 'ready';
  }

  legend();
  histogram();
  view();
})();
)js";
}

}  // namespace hexembed
