// reconplan plan report: reads the JSON and binary buffers that core/reconplan/report embedded in
// this page and shows the plan with three.js (r111, Debian's libjs-three): mesh, samples coloured
// by reconstructability h, camera frusta per flight, flight paths, a map on a lat/lon grid for
// georeferenced plans, and the summary, flights and plots panels.
// window.reconplanReport exposes the state for scripted use (tests drive the page with real mouse
// events; they read what the page shows from the DOM).
(function () {
  'use strict';

  const FLIGHT_COLORS = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f];
  const NO_FLIGHT = 0xffff;
  const NO_FLIGHT_COLOR = 0x555555;
  const BACKGROUND = 0xf4f5f7;
  const HIGHLIGHT = 0xff00aa;
  const PICK_RADIUS_PX = 12;
  const DEPTH_MAP_WIDTH = 512;

  const startMs = performance.now();
  const api = { ready: false, errors: [], selectedView: null };
  window.reconplanReport = api;

  // --- data -------------------------------------------------------------------------------------
  function readMeta() {
    return JSON.parse(document.getElementById('report-meta').textContent);
  }

  const TYPED = { f32: Float32Array, u32: Uint32Array, u16: Uint16Array, u8: Uint8Array, i8: Int8Array };

  function readBuffers() {
    const out = {};
    document.querySelectorAll('script[data-buffer]').forEach(function (node) {
      const text = node.textContent;
      const binary = atob(text);
      const bytes = new Uint8Array(binary.length);
      for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
      out[node.dataset.buffer] = new TYPED[node.dataset.type](bytes.buffer);
      node.textContent = '';  // let the browser free the text
    });
    return out;
  }

  // --- formatting -------------------------------------------------------------------------------
  function fmt(value, decimals) {
    if (value === undefined || value === null || Number.isNaN(value)) return '–';
    return Number(value).toFixed(decimals);
  }
  function fmtInt(value) {
    return value === undefined || value === null ? '–' : String(Math.round(value));
  }
  function pointer(object, path) {
    let node = object;
    for (const part of path.split('/').slice(1)) {
      if (node === undefined || node === null) return undefined;
      node = node[part];
    }
    return node;
  }
  function el(tag, attrs, children) {
    const node = document.createElement(tag);
    for (const key in attrs || {}) {
      if (key === 'text') node.textContent = attrs[key];
      else if (key === 'class') node.className = attrs[key];
      else node.setAttribute(key, attrs[key]);
    }
    for (const child of children || []) node.appendChild(child);
    return node;
  }
  /// A table cell showing summary.json's value at `path`; data-key names it for readers of the DOM.
  function figureCell(summary, path, format) {
    const value = pointer(summary, path);
    const td = el('td', { text: value === undefined ? '–' : format(value) });
    if (value !== undefined) td.dataset.key = path;
    return td;
  }
  function hexColor(c) {
    return '#' + ('000000' + c.toString(16)).slice(-6);
  }
  function flightColor(flight) {
    return flight === NO_FLIGHT ? NO_FLIGHT_COLOR : FLIGHT_COLORS[flight % FLIGHT_COLORS.length];
  }

  // --- panels -----------------------------------------------------------------------------------
  function buildSummaryPanel(meta) {
    const summary = meta.summary;
    const panel = document.getElementById('panel-summary');
    const pct = function (v) { return fmt(100 * v, 2) + ' %'; };
    const h = function (v) { return fmt(v, 3); };
    const rows = [
      ['samples', 'num_samples', fmtInt],
      ['active views', 'num_active_views', fmtInt],
      ['unseen samples |U|', 'num_unseen', fmtInt],
      ['unseen fraction', 'fraction_unseen', pct],
      ['mean h', 'mean_h', h],
      ['h 5 % quantile', 'h_quantiles/q05', h],
      ['h 25 % quantile', 'h_quantiles/q25', h],
      ['median h', 'h_quantiles/q50', h],
      ['h 75 % quantile', 'h_quantiles/q75', h],
      ['h 95 % quantile', 'h_quantiles/q95', h],
      ['h ≥ h_max', 'fraction_h_ge_hmax', pct],
      ['h ≥ 1', 'fraction_h_ge_1', pct],
      ['objective O', 'objective', function (v) { return Number(v).toPrecision(6); }],
    ];
    // Columns: a plan's initial and optimized figures, or the one set of `reconplan evaluate`.
    const columns = [['/results/initial_views/figures', 'initial'], ['/results/optimize/figures', 'optimized'], ['/figures', 'evaluated']]
      .filter(function (c) { return pointer(summary, c[0]); });
    const head = el('tr', {}, [el('th', { text: 'figure' })].concat(columns.map(function (c) { return el('th', { text: c[1] }); })));
    const body = rows.map(function (row) {
      return el('tr', {}, [el('td', { text: row[0] })].concat(columns.map(function (c) {
        return figureCell(summary, c[0] + '/' + row[1], row[2]);
      })));
    });
    panel.appendChild(el('h2', { text: columns.length > 1 ? 'Figures (initial → optimized)' : 'Figures' }));
    panel.appendChild(el('table', { id: 'figures-table' }, [el('thead', {}, [head]), el('tbody', {}, body)]));

    const trajectory = pointer(summary, '/results/trajectory');
    if (trajectory) {
      panel.appendChild(el('h2', { text: 'Flights' }));
      panel.appendChild(el('table', { id: 'totals-table' }, [el('tbody', {}, [
        el('tr', {}, [el('td', { text: 'flights' }), figureCell(summary, '/results/trajectory/flights', function (v) { return String(v.length); })]),
        el('tr', {}, [el('td', { text: 'distance (m)' }), figureCell(summary, '/results/trajectory/distance_m', function (v) { return fmt(v, 1); })]),
        el('tr', {}, [el('td', { text: 'duration (min)' }), figureCell(summary, '/results/trajectory/duration_s', function (v) { return fmt(v / 60, 2); })]),
        el('tr', {}, [el('td', { text: 'images' }), figureCell(summary, '/results/trajectory/images', fmtInt)]),
      ])]));
      const cell = panel.querySelector('[data-key="/results/trajectory/duration_s"]');
      if (cell) cell.dataset.unit = 'min';
    }

    panel.appendChild(el('h2', { text: 'Seconds per stage' }));
    // In pipeline order (summary.json's keys are sorted), stages of other versions after them.
    const order = ['scene', 'proxy', 'airspace', 'engine', 'initial_views', 'optimize', 'tour', 'trajectory', 'missions'];
    const rank = function (name) { const i = order.indexOf(name); return i < 0 ? order.length : i; };
    const stageNames = Object.keys(summary.stages || {}).sort(function (a, b) { return rank(a) - rank(b) || (a < b ? -1 : 1); });
    const stageRows = stageNames.map(function (name) {
      return el('tr', {}, [el('td', { text: name }), figureCell(summary, '/stages/' + name, function (v) { return fmt(v, 2); })]);
    });
    stageRows.push(el('tr', {}, [el('td', { text: 'total' }), figureCell(summary, '/total_seconds', function (v) { return fmt(v, 2); })]));
    panel.appendChild(el('table', { id: 'stages-table' }, [el('tbody', {}, stageRows)]));
    const skipped = summary.skipped || {};
    for (const name in skipped) panel.appendChild(el('p', { class: 'note', text: name + ' skipped: ' + skipped[name] }));

    panel.appendChild(el('h2', { text: 'Plan' }));
    const facts = [
      ['reconplan', summary.version || meta.reconplan_version],
      ['output directory', meta.output_dir],
      ['mesh shown', meta.mesh.file + ' (' + meta.mesh.display_triangles + ' of ' + meta.mesh.triangles + ' triangles)'],
      ['samples shown', meta.samples.display_count + ' of ' + meta.samples.count],
      ['camera', meta.camera.name + ', ' + fmt(meta.camera.horizontal_fov_deg, 1) + '° × ' + fmt(meta.camera.vertical_fov_deg, 1) + '°'],
      ['map frame', meta.map ? meta.map.frame : 'not georeferenced (set mission.geodetic_origin, or plan on a georeferenced proxy)'],
    ];
    panel.appendChild(el('table', {}, [el('tbody', {}, facts.map(function (f) {
      return el('tr', {}, [el('td', { text: f[0] }), el('td', { text: String(f[1]), style: 'white-space: normal; text-align: left' })]);
    }))]));
  }

  function buildFlightsPanel(meta) {
    const panel = document.getElementById('panel-flights');
    if (!meta.flights.length) {
      panel.appendChild(el('p', { class: 'hint', text: 'No flights: the plan has no tour (tour: none).' }));
      return;
    }
    const head = el('tr', {}, ['flight', 'views', 'images', 'duration (min)', 'distance (m)', 'max height above take-off (m)', 'routed legs']
      .map(function (t) { return el('th', { text: t }); }));
    const rows = meta.flights.map(function (f, i) {
      const key = '/results/trajectory/flights/' + i;
      const swatch = el('span', { class: 'swatch', style: 'display:inline-block;width:10px;height:10px;margin-right:4px;background:' + hexColor(flightColor(i)) });
      const name = el('td', {}, [swatch, document.createTextNode(String(f.index))]);
      const duration = figureCell(meta.summary, key + '/duration_s', function (v) { return fmt(v / 60, 2); });
      duration.dataset.unit = 'min';
      return el('tr', { 'data-flight': String(i) }, [
        name,
        figureCell(meta.summary, key + '/views', fmtInt),
        figureCell(meta.summary, key + '/images', fmtInt),
        duration,
        figureCell(meta.summary, key + '/distance_m', function (v) { return fmt(v, 1); }),
        el('td', { text: fmt(f.max_height_above_takeoff_m, 1), 'data-trajectory': 'max_height_above_takeoff_m' }),
        figureCell(meta.summary, key + '/routed_legs', fmtInt),
      ]);
    });
    panel.appendChild(el('table', { id: 'flights-table' }, [el('thead', {}, [head]), el('tbody', {}, rows)]));
    panel.appendChild(el('p', { class: 'note', text: 'Durations are the planner\'s estimate (flights.max_speed_mps, image interval); ' +
      'the height is above each flight\'s take-off point.' }));
  }

  function buildPlotsPanel(meta) {
    const panel = document.getElementById('panel-plots');
    if (!meta.plots.length) panel.appendChild(el('p', { class: 'hint', text: 'The plan wrote no plots.' }));
    for (const plot of meta.plots) {
      // As images: the SVG text stays inert (no scripts, no styles leaking into the page).
      const img = el('img', { alt: plot.file, src: 'data:image/svg+xml;base64,' + btoa(unescape(encodeURIComponent(plot.svg))) });
      panel.appendChild(el('div', { class: 'plot' }, [el('h2', { text: plot.file }), img]));
    }
    document.getElementById('config-yaml').textContent = meta.config_yaml || '(no config.yaml in the output directory)';
  }

  function setupTabs() {
    document.querySelectorAll('#tabs button').forEach(function (button) {
      button.addEventListener('click', function () { showPanel(button.dataset.panel); });
    });
  }
  function showPanel(name) {
    document.querySelectorAll('#tabs button').forEach(function (b) { b.classList.toggle('active', b.dataset.panel === name); });
    document.querySelectorAll('.panel').forEach(function (p) { p.classList.toggle('active', p.id === 'panel-' + name); });
  }

  // --- geometry ---------------------------------------------------------------------------------
  const DEG = Math.PI / 180;
  /// The camera axes of a view (docs/conventions.md): yaw clockwise from north, pitch up from the horizon.
  function viewAxes(yawDeg, pitchDeg) {
    const yaw = yawDeg * DEG, pitch = pitchDeg * DEG;
    const forward = new THREE.Vector3(Math.cos(pitch) * Math.sin(yaw), Math.cos(pitch) * Math.cos(yaw), Math.sin(pitch));
    const right = new THREE.Vector3(Math.cos(yaw), -Math.sin(yaw), 0);
    const down = new THREE.Vector3().crossVectors(forward, right);
    return { forward: forward, right: right, down: down };
  }

  function colormapLut(meta) {
    return new Uint8Array(meta.colormap.rgb);
  }

  function buildMesh(meta, buffers) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(buffers.mesh_positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(buffers.mesh_indices, 1));
    geometry.computeVertexNormals();
    const options = { side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 };
    if (buffers.mesh_colors) {
      geometry.setAttribute('color', new THREE.BufferAttribute(buffers.mesh_colors, 3, true));
      options.vertexColors = THREE.VertexColors;
    } else {
      options.color = 0xc9ccd2;
    }
    return new THREE.Mesh(geometry, new THREE.MeshLambertMaterial(options));
  }

  function buildSamples(meta, buffers) {
    if (!buffers.sample_positions) return null;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(buffers.sample_positions, 3));
    const colors = new Uint8Array(buffers.sample_positions.length);
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3, true));
    const material = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: THREE.VertexColors });
    return new THREE.Points(geometry, material);
  }

  function colorSamples(points, hValues, lut) {
    const colors = points.geometry.attributes.color;
    const array = colors.array;
    for (let i = 0; i < hValues.length; ++i) {
      const q = hValues[i] * 3;
      array[3 * i] = lut[q];
      array[3 * i + 1] = lut[q + 1];
      array[3 * i + 2] = lut[q + 2];
    }
    colors.needsUpdate = true;
  }

  /// Frustum wireframes (apex to four corners, and the image rectangle), one colour per flight.
  function buildFrusta(meta, buffers, length) {
    const poses = buffers.view_poses, flights = buffers.view_flight;
    const n = poses.length / 5;
    const tx = Math.tan(meta.camera.horizontal_fov_deg * DEG / 2), ty = Math.tan(meta.camera.vertical_fov_deg * DEG / 2);
    const positions = new Float32Array(n * 16 * 3), colors = new Float32Array(n * 16 * 3);
    // Vertex order per view: apex and corner c for c = 0..3, then the rectangle's edges. Plain
    // arithmetic (no vector objects per view): 10,000 views take milliseconds.
    const signs = [-1, -1, 1, -1, 1, 1, -1, 1];
    const order = [4, 0, 4, 1, 4, 2, 4, 3, 0, 1, 1, 2, 2, 3, 3, 0];
    const points = new Float32Array(15);
    const color = new THREE.Color();
    let k = 0;
    for (let v = 0; v < n; ++v) {
      const yaw = poses[5 * v + 3] * DEG, pitch = poses[5 * v + 4] * DEG;
      const fx = Math.cos(pitch) * Math.sin(yaw), fy = Math.cos(pitch) * Math.cos(yaw), fz = Math.sin(pitch);
      const rx = Math.cos(yaw), ry = -Math.sin(yaw);  // right (horizontal); down = forward × right
      const dx = -fz * ry, dy = fz * rx, dz = fx * ry - fy * rx;
      const ax = poses[5 * v], ay = poses[5 * v + 1], az = poses[5 * v + 2];
      for (let c = 0; c < 4; ++c) {
        const sx = signs[2 * c] * tx, sy = signs[2 * c + 1] * ty;
        points[3 * c] = ax + length * (fx + sx * rx + sy * dx);
        points[3 * c + 1] = ay + length * (fy + sx * ry + sy * dy);
        points[3 * c + 2] = az + length * (fz + sy * dz);
      }
      points[12] = ax; points[13] = ay; points[14] = az;
      color.setHex(flightColor(flights[v]));
      for (let i = 0; i < 16; ++i) {
        const p = 3 * order[i];
        positions[3 * k] = points[p]; positions[3 * k + 1] = points[p + 1]; positions[3 * k + 2] = points[p + 2];
        colors[3 * k] = color.r; colors[3 * k + 1] = color.g; colors[3 * k + 2] = color.b;
        ++k;
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
  }

  function buildViewCentres(buffers) {
    const poses = buffers.view_poses, n = poses.length / 5;
    const positions = new Float32Array(3 * n), colors = new Float32Array(3 * n);
    const color = new THREE.Color();
    for (let v = 0; v < n; ++v) {
      positions.set([poses[5 * v], poses[5 * v + 1], poses[5 * v + 2]], 3 * v);
      color.setHex(flightColor(buffers.view_flight[v]));
      colors.set([color.r, color.g, color.b], 3 * v);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    return new THREE.Points(geometry, new THREE.PointsMaterial({ size: 5, sizeAttenuation: false, vertexColors: THREE.VertexColors }));
  }

  function localToDisplay(meta, p) {
    return new THREE.Vector3(p[0] - meta.origin[0], p[1] - meta.origin[1], p[2] - meta.origin[2]);
  }

  function buildFlights(meta, buffers) {
    const group = new THREE.Group();
    const path = buffers.path_positions;
    meta.flights.forEach(function (f, i) {
      if (f.path_count < 2) return;
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(path.subarray(3 * f.path_offset, 3 * (f.path_offset + f.path_count)), 3));
      group.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: flightColor(i) })));
    });
    // Markers: home (black), take-off (green) and landing (red) of each flight.
    const markers = [];
    if (meta.home) markers.push([meta.home, 0x000000, 11]);
    for (const f of meta.flights) {
      if (f.takeoff) markers.push([f.takeoff, 0x1f9d3a, 8]);
      if (f.landing) markers.push([f.landing, 0xd0021b, 6]);
    }
    for (const m of markers) {
      const geometry = new THREE.BufferGeometry();
      const p = localToDisplay(meta, m[0]);
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array([p.x, p.y, p.z]), 3));
      const material = new THREE.PointsMaterial({ color: m[1], size: m[2], sizeAttenuation: false, depthTest: false });
      const point = new THREE.Points(geometry, material);
      point.renderOrder = 10;
      group.add(point);
    }
    return group;
  }

  function buildPolylines(lists, z, color, closed) {
    const group = new THREE.Group();
    for (const xy of lists) {
      const positions = new Float32Array((xy.length / 2 + (closed ? 1 : 0)) * 3);
      const count = xy.length / 2;
      for (let i = 0; i < count + (closed ? 1 : 0); ++i) {
        const j = i % count;
        positions.set([xy[2 * j], xy[2 * j + 1], z], 3 * i);
      }
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      group.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: color })));
    }
    return group;
  }
  function shiftXY(meta, xy) {
    const out = new Float32Array(xy.length);
    for (let i = 0; i < xy.length; i += 2) {
      out[i] = xy[i] - meta.origin[0];
      out[i + 1] = xy[i + 1] - meta.origin[1];
    }
    return out;
  }

  // --- the viewer -------------------------------------------------------------------------------
  function Viewer(meta, buffers) {
    this.meta = meta;
    this.buffers = buffers;
    const canvas = document.getElementById('scene-canvas');
    this.canvas = canvas;
    this.overlay = document.getElementById('overlay-canvas');
    this.renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(BACKGROUND);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 0.85));
    const sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(-0.4, -0.6, 1);
    this.scene.add(sun);

    const b = meta.bounds, o = meta.origin;
    this.box = new THREE.Box3(new THREE.Vector3(b[0] - o[0], b[1] - o[1], b[2] - o[2]), new THREE.Vector3(b[3] - o[0], b[4] - o[1], b[5] - o[2]));
    const size = this.box.getSize(new THREE.Vector3());
    this.extent = Math.max(size.x, size.y, size.z, 1);

    this.perspective = new THREE.PerspectiveCamera(45, 1, this.extent / 1000, this.extent * 20);
    this.perspective.up.set(0, 0, 1);
    this.ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, -this.extent * 10, this.extent * 10);
    this.ortho.up.set(0, 1, 0);
    this.camera = this.perspective;
    this.controls = new THREE.OrbitControls(this.camera, canvas);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', this.requestRender.bind(this));

    this.lut = colormapLut(meta);
    this.mesh = buffers.mesh_positions && buffers.mesh_positions.length ? buildMesh(meta, buffers) : null;
    if (this.mesh) this.scene.add(this.mesh);
    this.samples = buildSamples(meta, buffers);
    if (this.samples) this.scene.add(this.samples);
    // Frusta about as long as the views are apart (a footprint near the spacing): dense networks
    // stay readable, sparse ones visible.
    const viewCount = Math.max(1, buffers.view_poses.length / 5);
    const spacing = Math.sqrt(Math.max(1, size.x * size.y) / viewCount);
    const frustumLength = Math.max(0.5, Math.min(spacing, 0.03 * this.extent, 0.25 * (meta.camera.max_view_distance_m || this.extent)));
    this.frustumLength = frustumLength;
    this.frusta = buildFrusta(meta, buffers, frustumLength);
    this.viewCentres = buildViewCentres(buffers);
    this.scene.add(this.frusta, this.viewCentres);
    this.flights = buildFlights(meta, buffers);
    this.scene.add(this.flights);
    if (meta.geofence) {
      const z = this.box.min.z;
      this.geofence = new THREE.Group();
      this.geofence.add(buildPolylines(meta.geofence.include.map(function (xy) { return shiftXY(meta, xy); }), z, 0x2ca02c, true));
      this.geofence.add(buildPolylines(meta.geofence.exclude.map(function (xy) { return shiftXY(meta, xy); }), z, 0xd62728, true));
      this.scene.add(this.geofence);
    }
    this.graticule = null;
    if (meta.map) {
      this.graticule = buildPolylines(meta.map.graticule.map(function (line) { return shiftXY(meta, line.xy); }), this.box.min.z, 0x9aa3b0, false);
      this.graticule.visible = false;
      this.scene.add(this.graticule);
      this.tiles = new THREE.Group();
      this.tiles.visible = false;
      this.scene.add(this.tiles);
    }
    this.selection = new THREE.Group();
    this.selection.renderOrder = 5;
    this.scene.add(this.selection);
    this.mode = '3d';
    this.renderPending = false;
    window.addEventListener('resize', this.resize.bind(this));
    this.resize();
  }

  Viewer.prototype.resize = function () {
    const host = this.canvas.parentElement;
    const w = Math.max(1, host.clientWidth), h = Math.max(1, host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.perspective.aspect = w / h;
    this.perspective.updateProjectionMatrix();
    this.overlay.width = w * (window.devicePixelRatio || 1);
    this.overlay.height = h * (window.devicePixelRatio || 1);
    this.fitOrtho(false);
    this.render();
  };

  Viewer.prototype.requestRender = function () {
    if (this.renderPending) return;
    this.renderPending = true;
    const self = this;
    requestAnimationFrame(function () { self.renderPending = false; self.render(); });
  };

  Viewer.prototype.render = function () {
    this.renderer.render(this.scene, this.camera);
    this.drawOverlay();
  };

  Viewer.prototype.setHSet = function (name) {
    if (this.samples && this.buffers['h_' + name]) colorSamples(this.samples, this.buffers['h_' + name], this.lut);
    this.hSet = name;
    this.requestRender();
  };

  Viewer.prototype.lookFrom = function (direction) {
    const centre = this.box.getCenter(new THREE.Vector3());
    const sphere = this.box.getBoundingSphere(new THREE.Sphere());
    const fov = this.perspective.fov * DEG;
    const distance = 1.1 * sphere.radius / Math.sin(fov / 2) / Math.min(1, this.perspective.aspect);
    this.perspective.position.copy(centre).addScaledVector(direction.clone().normalize(), distance);
    this.controls.target.copy(centre);
    this.perspective.lookAt(centre);
    this.controls.update();
    this.requestRender();
  };
  Viewer.prototype.viewTop = function () { this.lookFrom(new THREE.Vector3(0, -0.001, 1)); };
  Viewer.prototype.viewOblique = function () { this.lookFrom(new THREE.Vector3(-0.6, -1, 0.8)); };
  Viewer.prototype.viewFit = function () {
    if (this.mode === 'map') { this.fitOrtho(true); return; }
    const direction = this.perspective.position.clone().sub(this.controls.target);
    this.lookFrom(direction.lengthSq() > 0 ? direction : new THREE.Vector3(-0.6, -1, 0.8));
  };

  Viewer.prototype.fitOrtho = function (render) {
    const host = this.canvas.parentElement;
    const aspect = Math.max(1, host.clientWidth) / Math.max(1, host.clientHeight);
    const size = this.box.getSize(new THREE.Vector3());
    const half = 0.55 * Math.max(size.x / aspect, size.y, 1);
    const centre = this.box.getCenter(new THREE.Vector3());
    this.ortho.left = -half * aspect; this.ortho.right = half * aspect;
    this.ortho.top = half; this.ortho.bottom = -half;
    this.ortho.zoom = 1;
    this.ortho.position.set(centre.x, centre.y, this.box.max.z + this.extent);
    this.ortho.lookAt(centre.x, centre.y, 0);
    this.ortho.updateProjectionMatrix();
    if (this.mode === 'map') {
      this.controls.target.set(centre.x, centre.y, 0);
      this.controls.update();
    }
    if (render) this.requestRender();
  };

  Viewer.prototype.setMode = function (mode) {
    if (mode === 'map' && !this.meta.map) return;
    this.mode = mode;
    this.controls.dispose();
    this.camera = mode === 'map' ? this.ortho : this.perspective;
    this.controls = new THREE.OrbitControls(this.camera, this.canvas);
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener('change', this.requestRender.bind(this));
    if (mode === 'map') {
      this.controls.enableRotate = false;
      this.controls.mouseButtons = { LEFT: THREE.MOUSE.PAN, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.PAN };
      this.fitOrtho(false);
      this.loadTiles();
    } else {
      this.viewOblique();
    }
    if (this.graticule) this.graticule.visible = mode === 'map';
    if (this.tiles) this.tiles.visible = mode === 'map';
    this.requestRender();
  };

  /// Web-Mercator tiles from the configured XYZ URL, placed through the page's lon/lat → local fit.
  Viewer.prototype.loadTiles = function () {
    const map = this.meta.map;
    if (!map.tile_url || this.tilesLoaded) return;
    this.tilesLoaded = true;
    const bounds = map.lon_lat_bounds, fit = map.lon_lat_to_local, meta = this.meta, self = this;
    const span = Math.max(bounds[2] - bounds[0], 1e-6);
    const zoom = Math.max(0, Math.min(19, Math.round(Math.log2(360 / span * 4))));
    const n = Math.pow(2, zoom);
    const tileX = function (lon) { return Math.floor((lon + 180) / 360 * n); };
    const tileY = function (lat) { const r = lat * DEG; return Math.floor((1 - Math.log(Math.tan(r) + 1 / Math.cos(r)) / Math.PI) / 2 * n); };
    const lonOf = function (x) { return x / n * 360 - 180; };
    const latOf = function (y) { return Math.atan(Math.sinh(Math.PI * (1 - 2 * y / n))) / DEG; };
    const toLocal = function (lon, lat) {
      const u = lon - fit.centre[0], v = lat - fit.centre[1];
      return new THREE.Vector3(fit.x[0] * u + fit.x[1] * v + fit.x[2] - meta.origin[0], fit.y[0] * u + fit.y[1] * v + fit.y[2] - meta.origin[1], self.box.min.z - 0.05);
    };
    const loader = new THREE.TextureLoader();
    loader.setCrossOrigin('anonymous');
    for (let x = tileX(bounds[0]); x <= tileX(bounds[2]); ++x) {
      for (let y = tileY(bounds[3]); y <= tileY(bounds[1]); ++y) {
        const url = map.tile_url.replace('{z}', zoom).replace('{x}', x).replace('{y}', y);
        const a = toLocal(lonOf(x), latOf(y)), b = toLocal(lonOf(x + 1), latOf(y)), c = toLocal(lonOf(x + 1), latOf(y + 1)), d = toLocal(lonOf(x), latOf(y + 1));
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array([d.x, d.y, d.z, c.x, c.y, c.z, b.x, b.y, b.z, a.x, a.y, a.z]), 3));
        geometry.setAttribute('uv', new THREE.BufferAttribute(new Float32Array([0, 0, 1, 0, 1, 1, 0, 1]), 2));
        geometry.setIndex([0, 1, 2, 0, 2, 3]);
        loader.load(url, function (texture) {
          self.tiles.add(new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ map: texture, side: THREE.DoubleSide })));
          self.requestRender();
        }, undefined, function () { console.warn('map tile not loaded: ' + url); });
      }
    }
  };

  /// Screen position (CSS pixels in the canvas) of a display-frame point; null if behind the camera.
  Viewer.prototype.toScreen = function (p) {
    const v = p.clone().project(this.camera);
    if (v.z < -1 || v.z > 1) return null;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    return { x: (v.x + 1) / 2 * w, y: (1 - v.y) / 2 * h };
  };

  Viewer.prototype.drawOverlay = function () {
    const ctx = this.overlay.getContext('2d');
    const ratio = window.devicePixelRatio || 1;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, this.overlay.width, this.overlay.height);
    if (this.mode !== 'map' || !this.meta.map) return;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight, meta = this.meta, self = this;
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#46505e';
    // Grid labels where each line enters the view.
    for (const line of meta.map.graticule) {
      for (let i = 0; i < line.xy.length; i += 2) {
        const s = self.toScreen(new THREE.Vector3(line.xy[i] - meta.origin[0], line.xy[i + 1] - meta.origin[1], self.box.min.z));
        if (s && s.x >= 0 && s.x <= w - 60 && s.y >= 12 && s.y <= h) {
          ctx.fillText(line.label, s.x + 2, s.y - 2);
          break;
        }
      }
    }
    // Scale bar: a round length of about 120 px.
    const metresPerPixel = (this.ortho.right - this.ortho.left) / this.ortho.zoom / w;
    const target = 120 * metresPerPixel, power = Math.pow(10, Math.floor(Math.log10(target)));
    let length = power;
    for (const m of [1, 2, 5, 10]) if (m * power <= target) length = m * power;
    const px = length / metresPerPixel, x0 = w - px - 20, y0 = h - 20;
    ctx.strokeStyle = '#1d2430';
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x0, y0 - 5); ctx.lineTo(x0, y0); ctx.lineTo(x0 + px, y0); ctx.lineTo(x0 + px, y0 - 5); ctx.stroke();
    ctx.fillStyle = '#1d2430';
    ctx.fillText((length >= 1000 ? length / 1000 + ' km' : length + ' m'), x0 + px / 2 - 12, y0 - 6);
    ctx.fillText('N ↑', w - 36, 20);
    if (meta.map.tile_url && meta.map.tile_attribution) ctx.fillText(meta.map.tile_attribution, 8, h - 6);
  };

  // --- picking and the selected view ----------------------------------------------------------------
  Viewer.prototype.pickView = function (x, y) {
    const poses = this.buffers.view_poses, n = poses.length / 5;
    const p = new THREE.Vector3();
    let best = -1, bestDistance = PICK_RADIUS_PX, bestDepth = Infinity;
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    for (let v = 0; v < n; ++v) {
      p.set(poses[5 * v], poses[5 * v + 1], poses[5 * v + 2]).project(this.camera);
      if (p.z < -1 || p.z > 1) continue;
      const d = Math.hypot((p.x + 1) / 2 * w - x, (1 - p.y) / 2 * h - y);
      if (d < bestDistance || (d === bestDistance && p.z < bestDepth)) {
        best = v; bestDistance = d; bestDepth = p.z;
      }
    }
    return best;
  };

  /// The displayed samples that view `v` sees: in its frustum, within d_max, facing it (normal
  /// within the engine's max observation angle) and not behind the mesh in a depth render from it.
  Viewer.prototype.samplesSeenBy = function (v) {
    const positions = this.buffers.sample_positions, normals = this.buffers.sample_normals;
    if (!positions || !this.mesh) return [];
    const meta = this.meta, poses = this.buffers.view_poses;
    const apex = new THREE.Vector3(poses[5 * v], poses[5 * v + 1], poses[5 * v + 2]);
    const axes = viewAxes(poses[5 * v + 3], poses[5 * v + 4]);
    const aspect = Math.tan(meta.camera.horizontal_fov_deg * DEG / 2) / Math.tan(meta.camera.vertical_fov_deg * DEG / 2);
    const dMax = meta.camera.max_view_distance_m > 0 ? meta.camera.max_view_distance_m : this.extent * 4;
    const near = Math.max(0.05, dMax / 5000);
    const camera = new THREE.PerspectiveCamera(meta.camera.vertical_fov_deg, aspect, near, dMax * 1.05);
    camera.position.copy(apex);
    camera.up.copy(axes.down).negate();
    camera.lookAt(apex.clone().add(axes.forward));
    camera.updateMatrixWorld();
    camera.updateProjectionMatrix();

    const width = DEPTH_MAP_WIDTH, height = Math.max(1, Math.round(DEPTH_MAP_WIDTH / aspect));
    if (!this.depthTarget || this.depthTarget.height !== height) {
      this.depthTarget = new THREE.WebGLRenderTarget(width, height);
      this.depthScene = new THREE.Scene();
      this.depthScene.add(new THREE.Mesh(this.mesh.geometry, new THREE.MeshDepthMaterial({ depthPacking: THREE.RGBADepthPacking, side: THREE.DoubleSide })));
    }
    this.renderer.setRenderTarget(this.depthTarget);
    this.renderer.setClearColor(0xffffff, 1);
    this.renderer.clear();
    this.renderer.render(this.depthScene, camera);
    const rgba = new Uint8Array(width * height * 4);
    this.renderer.readRenderTargetPixels(this.depthTarget, 0, 0, width, height, rgba);
    this.renderer.setRenderTarget(null);
    this.renderer.setClearColor(BACKGROUND);

    // three.js packDepthToRGBA / unpackRGBAToDepth: depth = dot(rgba, 255/256 / (256³, 256², 256, 1)).
    const f = 255 / 256, k0 = f / (256 * 256 * 256), k1 = f / (256 * 256), k2 = f / 256, k3 = f;
    const linear = function (d) { return near * camera.far / (camera.far - d * (camera.far - near)); };
    const cosMax = Math.cos(meta.camera.max_observation_angle_deg * DEG);
    const seen = [];
    const s = new THREE.Vector3(), toCamera = new THREE.Vector3(), ndc = new THREE.Vector3();
    for (let i = 0; i < positions.length / 3; ++i) {
      s.set(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
      toCamera.subVectors(apex, s);
      const distance = toCamera.length();
      if (distance > dMax || distance < 1e-6) continue;
      if (normals) {
        const facing = (normals[3 * i] * toCamera.x + normals[3 * i + 1] * toCamera.y + normals[3 * i + 2] * toCamera.z) / (127 * distance);
        if (facing < cosMax) continue;
      }
      const depthAlongAxis = -toCamera.dot(axes.forward);
      if (depthAlongAxis <= near) continue;
      ndc.copy(s).project(camera);
      if (ndc.x < -1 || ndc.x > 1 || ndc.y < -1 || ndc.y > 1) continue;
      const px = Math.min(width - 1, Math.floor((ndc.x + 1) / 2 * width)), py = Math.min(height - 1, Math.floor((ndc.y + 1) / 2 * height));
      const o = 4 * (py * width + px);
      const surface = linear(rgba[o] / 255 * k0 + rgba[o + 1] / 255 * k1 + rgba[o + 2] / 255 * k2 + rgba[o + 3] / 255 * k3);
      // A sample lies on the surface it stands for: tolerate the depth map's pixel size and the
      // display mesh's simplification.
      if (depthAlongAxis <= surface + 0.1 + 0.01 * depthAlongAxis) seen.push(i);
    }
    return seen;
  };

  Viewer.prototype.selectView = function (v) {
    this.selection.children.slice().forEach(function (c) { this.selection.remove(c); c.geometry.dispose(); }, this);
    api.selectedView = v;
    const panel = document.getElementById('panel-view');
    panel.innerHTML = '';
    if (v < 0) {
      panel.appendChild(el('p', { class: 'hint', text: 'Click a camera in the 3D view to see its pose and the samples it sees.' }));
      this.requestRender();
      return;
    }
    const meta = this.meta, poses = this.buffers.view_poses, o = meta.origin;
    const flight = this.buffers.view_flight[v];
    const local = [poses[5 * v] + o[0], poses[5 * v + 1] + o[1], poses[5 * v + 2] + o[2]];
    const seen = this.samplesSeenBy(v);

    // Highlight: the view's frustum drawn long (to d_max) and its samples.
    const single = buildFrusta(meta, { view_poses: poses.subarray(5 * v, 5 * v + 5), view_flight: new Uint16Array([flight]) },
      Math.max(this.frustumLength, 0.35 * (meta.camera.max_view_distance_m || this.frustumLength)));
    single.material = new THREE.LineBasicMaterial({ color: HIGHLIGHT, depthTest: false });
    single.renderOrder = 20;
    this.selection.add(single);
    if (seen.length) {
      const positions = new Float32Array(3 * seen.length);
      seen.forEach(function (i, k) { positions.set(this.buffers.sample_positions.subarray(3 * i, 3 * i + 3), 3 * k); }, this);
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      const points = new THREE.Points(geometry, new THREE.PointsMaterial({ color: HIGHLIGHT, size: 3, sizeAttenuation: false }));
      points.renderOrder = 15;
      this.selection.add(points);
    }

    let meanH = null;
    const h = this.buffers['h_' + this.hSet];
    if (h && seen.length) meanH = seen.reduce(function (a, i) { return a + h[i]; }, 0) / seen.length / 255 * meta.colormap.h_clamp;
    const rows = [
      ['view', String(v), 'view-id'],
      ['flight', flight === NO_FLIGHT ? 'none' : String(flight + 1) + ' (photo ' + (this.buffers.view_order[v] + 1) + ')', 'view-flight'],
      ['x east (m)', fmt(local[0], 3), 'view-x'],
      ['y north (m)', fmt(local[1], 3), 'view-y'],
      ['z up (m)', fmt(local[2], 3), 'view-z'],
      ['yaw (° from north)', fmt(poses[5 * v + 3], 2), 'view-yaw'],
      ['pitch (°, −90 nadir)', fmt(poses[5 * v + 4], 2), 'view-pitch'],
      ['samples seen (shown)', String(seen.length), 'view-samples'],
      ['their mean h (' + (this.hSet || '') + ', clamped to ' + meta.colormap.h_clamp + ')', meanH === null ? '–' : fmt(Math.min(meanH, meta.colormap.h_clamp), 2), 'view-mean-h'],
    ];
    panel.appendChild(el('h2', { text: 'Selected view' }));
    panel.appendChild(el('table', { id: 'view-table' }, [el('tbody', {}, rows.map(function (r) {
      return el('tr', {}, [el('td', { text: r[0] }), el('td', { text: r[1], id: r[2] })]);
    }))]));
    panel.appendChild(el('p', { class: 'note', text: 'Local frame of the plan (views.json). Samples: of the ' + meta.samples.display_count +
      ' shown, those in the view\'s frustum, within d_max = ' + fmt(meta.camera.max_view_distance_m, 1) + ' m, facing it within ' +
      fmt(meta.camera.max_observation_angle_deg, 0) + '° and not hidden by the shown mesh (a ' + DEPTH_MAP_WIDTH +
      '-pixel depth render); magenta in the 3D view. The planner itself tests against the proxy.' }));
    showPanel('view');
    this.requestRender();
  };

  // --- legend and wiring ------------------------------------------------------------------------------
  function buildLegend(meta) {
    const legend = document.getElementById('legend');
    if (meta.samples.display_count) {
      const bar = el('canvas', { width: '256', height: '1' });
      const ctx = bar.getContext('2d');
      const image = ctx.createImageData(256, 1);
      for (let q = 0; q < 256; ++q) {
        image.data.set([meta.colormap.rgb[3 * q], meta.colormap.rgb[3 * q + 1], meta.colormap.rgb[3 * q + 2], 255], 4 * q);
      }
      ctx.putImageData(image, 0, 0);
      const ticks = el('div', { class: 'ticks' }, [0, 1, 2, 3].filter(function (t) { return t <= meta.colormap.h_clamp; }).map(function (t) {
        return el('span', { text: t === meta.colormap.h_clamp ? '≥ ' + t : String(t) });
      }));
      legend.appendChild(el('div', { text: 'reconstructability h of the samples' }));
      legend.appendChild(bar);
      legend.appendChild(ticks);
    }
    const rows = meta.flights.slice(0, 10).map(function (f, i) {
      return el('div', { class: 'row' }, [el('span', { class: 'swatch', style: 'background:' + hexColor(flightColor(i)) }), el('span', { text: 'flight ' + f.index })]);
    });
    if (meta.flights.length > 10) rows.push(el('div', { class: 'row', text: '… ' + meta.flights.length + ' flights (colours repeat)' }));
    if (meta.flights.length) {
      rows.push(el('div', { class: 'row' }, [el('span', { class: 'swatch', style: 'background:#000' }), el('span', { text: 'home' }),
        el('span', { class: 'swatch', style: 'background:#1f9d3a' }), el('span', { text: 'take-off' }),
        el('span', { class: 'swatch', style: 'background:#d0021b' }), el('span', { text: 'landing' })]));
    }
    rows.forEach(function (r) { legend.appendChild(r); });
  }

  function wire(viewer, meta) {
    const select = document.getElementById('h-set');
    for (const set of meta.samples.h_sets || []) select.appendChild(el('option', { value: set.name, text: set.label }));
    select.value = (meta.samples.h_sets || []).some(function (s) { return s.name === 'optimized'; }) ? 'optimized' : select.value;
    select.disabled = !select.options.length;
    select.addEventListener('change', function () { viewer.setHSet(select.value); if (api.selectedView >= 0 && api.selectedView !== null) viewer.selectView(api.selectedView); });
    if (select.value) viewer.setHSet(select.value);

    const modeButtons = { '3d': document.getElementById('mode-3d'), map: document.getElementById('mode-map') };
    modeButtons.map.disabled = !meta.map;
    if (!meta.map) modeButtons.map.title = 'The plan is not georeferenced (no mission.geodetic_origin and no proxy CRS)';
    for (const mode in modeButtons) {
      modeButtons[mode].addEventListener('click', function () {
        viewer.setMode(mode);
        for (const m in modeButtons) modeButtons[m].classList.toggle('active', m === mode);
        document.getElementById('view-top').disabled = mode === 'map';
        document.getElementById('view-oblique').disabled = mode === 'map';
      });
    }
    document.getElementById('view-top').addEventListener('click', function () { viewer.viewTop(); });
    document.getElementById('view-oblique').addEventListener('click', function () { viewer.viewOblique(); });
    document.getElementById('view-fit').addEventListener('click', function () { viewer.viewFit(); });
    const layers = { 'show-mesh': [viewer.mesh], 'show-samples': [viewer.samples], 'show-frusta': [viewer.frusta, viewer.viewCentres], 'show-flights': [viewer.flights] };
    for (const id in layers) {
      const box = document.getElementById(id);
      box.addEventListener('change', function () {
        for (const object of layers[id]) if (object) object.visible = box.checked;
        viewer.requestRender();
      });
    }
    // A click (not a drag) on the canvas selects the nearest camera within a few pixels.
    let down = null;
    viewer.canvas.addEventListener('mousedown', function (e) { down = { x: e.clientX, y: e.clientY }; }, true);
    viewer.canvas.addEventListener('click', function (e) {
      if (!down || Math.hypot(e.clientX - down.x, e.clientY - down.y) > 4) return;
      const rect = viewer.canvas.getBoundingClientRect();
      const v = viewer.pickView(e.clientX - rect.left, e.clientY - rect.top);
      if (v >= 0) viewer.selectView(v);
    });
  }

  function start() {
    const status = document.getElementById('status');
    try {
      const t0 = performance.now();
      const meta = readMeta();
      const buffers = readBuffers();
      const t1 = performance.now();
      api.meta = meta;
      document.getElementById('subtitle').textContent = meta.output_dir + ' · ' + meta.views.count + ' views · ' +
        meta.flights.length + ' flights · ' + meta.samples.count + ' samples · reconplan ' + meta.reconplan_version;
      setupTabs();
      buildSummaryPanel(meta);
      buildFlightsPanel(meta);
      buildPlotsPanel(meta);
      buildLegend(meta);
      const viewer = new Viewer(meta, buffers);
      api.viewer = viewer;
      wire(viewer, meta);
      viewer.viewOblique();
      // report.html#map opens on the map (links and screenshots of georeferenced plans).
      if (window.location.hash === '#map' && meta.map) document.getElementById('mode-map').click();
      viewer.render();
      api.viewScreenPosition = function (v) {
        const p = buffers.view_poses;
        const s = viewer.toScreen(new THREE.Vector3(p[5 * v], p[5 * v + 1], p[5 * v + 2]));
        if (!s) return null;
        const rect = viewer.canvas.getBoundingClientRect();
        return { x: rect.left + s.x, y: rect.top + s.y };
      };
      api.canvasRect = function () { const r = viewer.canvas.getBoundingClientRect(); return { x: r.left, y: r.top, width: r.width, height: r.height }; };
      const t2 = performance.now();
      api.timingsMs = { data: t1 - t0, scene: t2 - t1 };
      requestAnimationFrame(function () { api.timingsMs.first_frame = performance.now() - t2; });
      api.loadMs = performance.now() - startMs;
      api.readyAtMs = performance.now();  // since navigation start
      api.readyEpochMs = Date.now();
      status.textContent = meta.samples.display_count + ' of ' + meta.samples.count + ' samples shown · ready in ' + (api.loadMs / 1000).toFixed(2) + ' s';
      api.ready = true;
      document.body.dataset.ready = '1';
    } catch (error) {
      status.textContent = 'report error: ' + error.message;
      status.className = 'error';
      api.errors.push(String(error && error.stack || error));
      console.error(error);
    }
  }

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
