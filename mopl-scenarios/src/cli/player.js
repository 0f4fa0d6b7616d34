//! The mopl player: the scene in 3-D on a 2-D canvas (perspective, flat shading, triangles
//! drawn far to near), the plan played from per-frame poses, and the tool's path coloured by
//! primitive kind. Written for this project; it uses no library.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("mopl-data").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const frames = data.frames;
  const count = frames.t.length;
  const duration = frames.t[count - 1] || 0;
  const KIND = { transit: "#1f5fd6", transport: "#d62728" };
  const NEAR = 0.02;

  document.getElementById("title").textContent = data.title;

  // ---- Geometry ------------------------------------------------------------------------
  // A pose (x, y, z, qx, qy, qz, qw at `o` in `p`) as a 3 × 4 row-major matrix.
  function matrix(p, o) {
    let qx = p[o + 3], qy = p[o + 4], qz = p[o + 5], qw = p[o + 6];
    const n = Math.hypot(qx, qy, qz, qw) || 1;
    qx /= n; qy /= n; qz /= n; qw /= n;
    return [
      1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy), p[o],
      2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx), p[o + 1],
      2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy), p[o + 2],
    ];
  }
  function apply(m, v, i, out, j) {
    const x = v[i], y = v[i + 1], z = v[i + 2];
    out[j] = m[0] * x + m[1] * y + m[2] * z + m[3];
    out[j + 1] = m[4] * x + m[5] * y + m[6] * z + m[7];
    out[j + 2] = m[8] * x + m[9] * y + m[10] * z + m[11];
  }
  function bodyMatrix(body, frame) {
    if (body.pose) return body.matrix || (body.matrix = matrix(body.pose, 0));
    return matrix(frames.poses, (frame * data.tracks + body.track) * 7);
  }

  // Shades of each colour, so that no string is built per triangle.
  const SHADES = 24;
  function shades(hex) {
    const n = parseInt(hex.slice(1), 16);
    const c = [(n >> 16) & 255, (n >> 8) & 255, n & 255];
    const out = [];
    for (let s = 0; s < SHADES; s++) {
      const k = 0.42 + 0.58 * s / (SHADES - 1);
      out.push("rgb(" + c.map(function (x) { return Math.round(x * k); }).join(",") + ")");
    }
    return out;
  }
  data.bodies.forEach(function (b) { b.shades = shades(b.color); });

  // The scene's extent, for the first view: fixed bodies, the moving ones at the first and
  // last frames, and the tool's path.
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(x, y, z) {
    lo[0] = Math.min(lo[0], x); lo[1] = Math.min(lo[1], y); lo[2] = Math.min(lo[2], z);
    hi[0] = Math.max(hi[0], x); hi[1] = Math.max(hi[1], y); hi[2] = Math.max(hi[2], z);
  }
  const scratch = [0, 0, 0];
  [0, count - 1].forEach(function (frame) {
    data.bodies.forEach(function (b) {
      const m = bodyMatrix(b, frame), v = data.meshes[b.mesh].v;
      for (let i = 0; i < v.length; i += 3) {
        apply(m, v, i, scratch, 0);
        grow(scratch[0], scratch[1], scratch[2]);
      }
    });
  });
  for (let i = 0; i < frames.tool.length; i += 3) grow(frames.tool[i], frames.tool[i + 1], frames.tool[i + 2]);
  if (!isFinite(lo[0])) { lo.fill(-1); hi.fill(1); }
  const centre = [0, 1, 2].map(function (k) { return (lo[k] + hi[k]) / 2; });
  const radius = Math.max(0.25, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2);

  // ---- Camera --------------------------------------------------------------------------
  const home = { yaw: -2.1, pitch: 0.55, dist: radius * 2.6, target: centre.slice() };
  const cam = { yaw: home.yaw, pitch: home.pitch, dist: home.dist, target: home.target.slice() };
  let eye, right, up, fwd, focal, width, height;
  function basis() {
    const cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    const back = [cp * Math.cos(cam.yaw), cp * Math.sin(cam.yaw), sp];
    eye = cam.target.map(function (t, k) { return t + cam.dist * back[k]; });
    fwd = back.map(function (x) { return -x; });
    right = [fwd[1], -fwd[0], 0];
    const n = Math.hypot(right[0], right[1]) || 1;
    right = [right[0] / n, right[1] / n, 0];
    up = [right[1] * fwd[2] - right[2] * fwd[1], right[2] * fwd[0] - right[0] * fwd[2],
      right[0] * fwd[1] - right[1] * fwd[0]];
    focal = 0.5 * height / Math.tan(0.45);
  }
  // World point (x, y, z) to screen x, y and depth, into out[j..j + 3].
  function project(x, y, z, out, j) {
    const dx = x - eye[0], dy = y - eye[1], dz = z - eye[2];
    const cz = dx * fwd[0] + dy * fwd[1] + dz * fwd[2];
    const cx = dx * right[0] + dy * right[1] + dz * right[2];
    const cy = dx * up[0] + dy * up[1] + dz * up[2];
    out[j] = width / 2 + focal * cx / cz;
    out[j + 1] = height / 2 - focal * cy / cz;
    out[j + 2] = cz;
  }

  // ---- Drawing -------------------------------------------------------------------------
  let triangles = 0;
  data.meshes.forEach(function (m) { triangles += m.f.length / 3; });
  const depth = new Float64Array(triangles), screen = new Float64Array(triangles * 6);
  const colour = new Array(triangles), order = new Uint32Array(triangles);
  let world = new Float64Array(0), proj = new Float64Array(0);

  function line(points, style, widthPx, dash) {
    ctx.strokeStyle = style; ctx.lineWidth = widthPx; ctx.setLineDash(dash || []);
    ctx.beginPath();
    let open = false;
    const p = [0, 0, 0];
    for (let i = 0; i < points.length; i += 3) {
      project(points[i], points[i + 1], points[i + 2], p, 0);
      if (p[2] < NEAR) { open = false; continue; }
      if (open) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
      open = true;
    }
    ctx.stroke();
    ctx.setLineDash([]);
  }

  function grid() {
    const step = Math.pow(10, Math.floor(Math.log10(radius)));
    const x0 = Math.floor((centre[0] - 2 * radius) / step) * step;
    const y0 = Math.floor((centre[1] - 2 * radius) / step) * step;
    const n = Math.ceil(4 * radius / step);
    for (let i = 0; i <= n; i++) {
      line([x0 + i * step, y0, 0, x0 + i * step, y0 + n * step, 0], "#dde0e6", 1);
      line([x0, y0 + i * step, 0, x0 + n * step, y0 + i * step, 0], "#dde0e6", 1);
    }
  }

  function meshes(frame) {
    const light = [0.35 * right[0] - fwd[0] + 0.6 * up[0], 0.35 * right[1] - fwd[1] + 0.6 * up[1],
      0.35 * right[2] - fwd[2] + 0.6 * up[2]];
    const ln = Math.hypot(light[0], light[1], light[2]);
    let t = 0;
    data.bodies.forEach(function (b) {
      const mesh = data.meshes[b.mesh], v = mesh.v, f = mesh.f;
      if (world.length < v.length) { world = new Float64Array(v.length); proj = new Float64Array(v.length); }
      const m = bodyMatrix(b, frame);
      for (let i = 0; i < v.length; i += 3) {
        apply(m, v, i, world, i);
        project(world[i], world[i + 1], world[i + 2], proj, i);
      }
      for (let k = 0; k < f.length; k += 3) {
        const a = 3 * f[k], c = 3 * f[k + 1], d = 3 * f[k + 2];
        if (proj[a + 2] < NEAR || proj[c + 2] < NEAR || proj[d + 2] < NEAR) continue;
        const ux = world[c] - world[a], uy = world[c + 1] - world[a + 1], uz = world[c + 2] - world[a + 2];
        const vx = world[d] - world[a], vy = world[d + 1] - world[a + 1], vz = world[d + 2] - world[a + 2];
        const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        const nn = Math.hypot(nx, ny, nz) * ln;
        const s = nn > 0 ? Math.abs(nx * light[0] + ny * light[1] + nz * light[2]) / nn : 1;
        depth[t] = Math.max(proj[a + 2], proj[c + 2], proj[d + 2]) + proj[a + 2] + proj[c + 2] + proj[d + 2];
        const o = 6 * t;
        screen[o] = proj[a]; screen[o + 1] = proj[a + 1];
        screen[o + 2] = proj[c]; screen[o + 3] = proj[c + 1];
        screen[o + 4] = proj[d]; screen[o + 5] = proj[d + 1];
        colour[t] = b.shades[Math.min(SHADES - 1, Math.floor(s * SHADES))];
        order[t] = t;
        t++;
      }
    });
    const sorted = order.subarray(0, t).sort(function (i, j) { return depth[j] - depth[i]; });
    ctx.lineJoin = "round";
    ctx.lineWidth = 0.6;
    for (let k = 0; k < sorted.length; k++) {
      const i = sorted[k], o = 6 * i;
      ctx.beginPath();
      ctx.moveTo(screen[o], screen[o + 1]);
      ctx.lineTo(screen[o + 2], screen[o + 3]);
      ctx.lineTo(screen[o + 4], screen[o + 5]);
      ctx.closePath();
      ctx.fillStyle = colour[i];
      ctx.strokeStyle = colour[i];
      ctx.fill();
      ctx.stroke();
    }
  }

  function supports() {
    data.supports.forEach(function (s) {
      line([s.x[0], s.y[0], s.z, s.x[1], s.y[0], s.z, s.x[1], s.y[1], s.z, s.x[0], s.y[1], s.z,
        s.x[0], s.y[0], s.z], "rgba(40, 140, 60, 0.8)", 1.2, [5, 4]);
    });
  }

  // The tool's path, one polyline per segment in its kind's colour: faint ahead, solid behind.
  function path(frame) {
    if (count < 2) return;
    let start = 0;
    for (let i = 1; i <= count; i++) {
      if (i < count && frames.segment[i] === frames.segment[start]) continue;
      const info = data.segments[frames.segment[start]];
      const style = KIND[info ? info.kind : "transit"] || KIND.transit;
      const from = Math.max(0, start - 1);
      const done = Math.min(i, frame + 1);
      ctx.globalAlpha = 0.3;
      line(frames.tool.slice(3 * from, 3 * i), style, 2);
      ctx.globalAlpha = 1;
      if (done > from + 1) line(frames.tool.slice(3 * from, 3 * done), style, 2.5);
      start = i;
    }
    const p = [0, 0, 0];
    project(frames.tool[3 * frame], frames.tool[3 * frame + 1], frames.tool[3 * frame + 2], p, 0);
    if (p[2] > NEAR) {
      ctx.fillStyle = "#111";
      ctx.beginPath();
      ctx.arc(p[0], p[1], 3.5, 0, 2 * Math.PI);
      ctx.fill();
    }
  }

  // ---- Playback ------------------------------------------------------------------------
  let time = 0, playing = count > 1, speed = 1, last = null, dirty = true;
  // `#t=0.4`: open paused 40 % of the way; `&bare`: the bodies alone, without the path, the
  // controls and the text (for comparing frames).
  const hash = /(?:^|[#&])t=([0-9.]+)/.exec(location.hash);
  if (hash) { time = Math.min(1, parseFloat(hash[1])) * duration; playing = false; }
  const bare = /(?:^|[#&])bare(?:&|$)/.test(location.hash);
  if (bare) {
    ["hud", "title", "help", "legend", "joints"].forEach(function (id) {
      document.getElementById(id).style.display = "none";
    });
  }
  const play = document.getElementById("play"), scrub = document.getElementById("scrub");
  const speedBox = document.getElementById("speed"), label = document.getElementById("label");
  const jointsBox = document.getElementById("joints");

  function frameAt(t) {
    let a = 0, b = count - 1;
    while (a < b) {
      const m = (a + b + 1) >> 1;
      if (frames.t[m] <= t) a = m; else b = m - 1;
    }
    return a;
  }

  function hud(frame) {
    play.textContent = playing ? "Pause" : "Play";
    scrub.value = String(duration > 0 ? Math.round(1000 * time / duration) : 0);
    const info = data.segments[frames.segment[frame]];
    label.textContent = info
      ? "segment " + (frames.segment[frame] + 1) + " of " + data.segments.length + ": " +
        info.kind + " (" + info.primitive + ", " + info.contact + ")  " +
        time.toFixed(1) + " / " + duration.toFixed(1) + " s"
      : "no plan: the scene at the start";
    // The robot's joints by their names, at this frame.
    const dof = data.joints.length;
    jointsBox.textContent = data.joints.map(function (j, i) {
      const v = frames.q[dof * frame + i];
      return j.name + "  " + v.toFixed(3).padStart(7) +
        (j.turns ? " rad " + (v * 180 / Math.PI).toFixed(1).padStart(7) + "°" : "");
    }).join("\n");
  }

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    width = w; height = h;
    basis();
    const frame = frameAt(time);
    ctx.fillStyle = "#f4f5f7";
    ctx.fillRect(0, 0, w, h);
    grid();
    meshes(frame);
    if (!bare) { supports(); path(frame); }
    hud(frame);
    const root = document.documentElement.dataset;
    root.frame = String(frame);
    root.resources = String(performance.getEntriesByType("resource").length);
    root.ready = "1";
  }

  function tick(now) {
    if (playing && last !== null) {
      time += (now - last) / 1000 * speed;
      if (time > duration) time = 0;
      dirty = true;
    }
    last = now;
    if (dirty) { dirty = false; draw(); }
    requestAnimationFrame(tick);
  }

  function seek(fraction) {
    time = Math.max(0, Math.min(1, fraction)) * duration;
    dirty = true;
  }

  play.addEventListener("click", function () { playing = !playing && count > 1; dirty = true; });
  scrub.addEventListener("input", function () { seek(Number(scrub.value) / 1000); });
  speedBox.addEventListener("change", function () { speed = Number(speedBox.value); });
  window.addEventListener("resize", function () { dirty = true; });
  window.addEventListener("keydown", function (e) {
    if (e.key === " ") { playing = !playing && count > 1; dirty = true; e.preventDefault(); }
  });

  // Orbit with the left button, pan with the right one or with shift, zoom with the wheel;
  // a double click brings the first view back.
  let drag = null;
  canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const k = cam.dist * 0.0016;
      for (let i = 0; i < 3; i++) cam.target[i] += (-dx * right[i] + dy * up[i]) * k;
    } else {
      cam.yaw -= dx * 0.008;
      cam.pitch = Math.max(-1.5, Math.min(1.5, cam.pitch + dy * 0.008));
    }
    dirty = true;
  });
  canvas.addEventListener("wheel", function (e) {
    cam.dist *= Math.exp(e.deltaY * 0.001);
    dirty = true;
    e.preventDefault();
  }, { passive: false });
  canvas.addEventListener("dblclick", function () {
    cam.yaw = home.yaw; cam.pitch = home.pitch; cam.dist = home.dist; cam.target = home.target.slice();
    dirty = true;
  });

  window.mopl = {
    seek: seek,
    play: function () { playing = count > 1; dirty = true; },
    pause: function () { playing = false; dirty = true; },
    frame: function () { return frameAt(time); },
    duration: duration,
  };
  draw();
  requestAnimationFrame(tick);
})();
