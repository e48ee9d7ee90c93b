// Draws the report's interactive plots with Chart.js (3.x, copied from Debian's libjs-chart.js) from the data
// scripts of the site (data/*.js set window.ipbenchData[...]). Nothing is fetched: fetch() and XHR do not work
// from file://. Sets window.ipbenchReady when every chart is drawn, so tests know when to look.
(function () {
  'use strict';
  const data = window.ipbenchData || {};
  // Okabe-Ito's colour-blind-safe palette, then a few more for larger sets.
  const palette = ['#0072B2', '#E69F00', '#009E73', '#D55E00', '#CC79A7', '#56B4E9', '#000000', '#F0E442',
                   '#882255', '#44AA99', '#999933', '#AA4499'];
  const color = (i) => palette[i % palette.length];
  const base = {
    animation: false,
    responsive: true,
    maintainAspectRatio: false,
    parsing: false,
    plugins: { legend: { position: 'bottom' } },
  };
  const axis = (title, extra) => Object.assign({ type: 'linear', title: { display: true, text: title } }, extra || {});

  function traceChart(canvas, d) {
    const signal = canvas.dataset.signal;
    const datasets = Object.keys(d.controllers).map((name, i) => {
      const tr = d.controllers[name];
      const points = [];
      const ys = tr[signal] || [];
      for (let k = 0; k < tr.t.length; ++k) if (ys[k] !== null && ys[k] !== undefined) points.push({ x: tr.t[k], y: ys[k] });
      return { label: name, data: points, borderColor: color(i), backgroundColor: color(i), borderWidth: 1.5,
               pointRadius: 0, pointHitRadius: 4 };
    });
    // The reference of a tracking scenario, once (every controller has the same), where it is not all zero.
    const first = d.controllers[Object.keys(d.controllers)[0]];
    if (signal === 'x' && first && first.x_ref && first.x_ref.some((v) => v !== 0 && v !== null)) {
      datasets.push({ label: 'reference', data: first.t.map((t, k) => ({ x: t, y: first.x_ref[k] })),
                      borderColor: '#888888', backgroundColor: '#888888', borderDash: [6, 4], borderWidth: 1.5,
                      pointRadius: 0 });
    }
    return new Chart(canvas, {
      type: 'line',
      data: { datasets },
      options: Object.assign({}, base, {
        interaction: { mode: 'nearest', axis: 'x', intersect: false },
        scales: { x: axis('t [s]'), y: axis(canvas.dataset.axis, { type: 'linear' }) },
      }),
    });
  }

  function frontChart(canvas, d) {
    const datasets = [];
    Object.keys(d.controllers).forEach((name, i) => {
      const c = d.controllers[name];
      const front = c.front.map((p) => ({ x: p[0], y: p[1] })).sort((a, b) => a.x - b.x);
      datasets.push({ label: name, data: front, showLine: true, borderColor: color(i), backgroundColor: color(i),
                      pointRadius: 3, borderWidth: 1 });
      if (c.default) datasets.push({ label: name + ' default', data: [{ x: c.default[0], y: c.default[1] }],
                                     borderColor: color(i), backgroundColor: color(i), pointRadius: 7,
                                     pointStyle: 'triangle' });
    });
    return new Chart(canvas, {
      type: 'scatter',
      data: { datasets },
      options: Object.assign({}, base, {
        scales: { x: axis('control effort, integral of u^2 [N^2 s] (test seeds)', { type: 'logarithmic' }),
                  y: axis('peak abs(theta) [rad] (test seeds)', { type: 'logarithmic' }) },
      }),
    });
  }

  function sweepChart(canvas, d) {
    const q = d.quantiles;
    let mid = q.indexOf('q0.5');
    if (mid < 0) mid = Math.floor(q.length / 2);
    const datasets = [];
    Object.keys(d.controllers).forEach((name, i) => {
      const pts = d.controllers[name];
      q.forEach((qn, k) => {
        const line = pts.filter((p) => p[k + 1] !== null).map((p) => ({ x: p[0], y: p[k + 1] }));
        datasets.push({ label: k === mid ? name : name + ' ' + qn, data: line, showLine: true, borderColor: color(i),
                        backgroundColor: color(i), borderDash: k === mid ? [] : [5, 4],
                        borderWidth: k === mid ? 2 : 1, pointRadius: k === mid ? 3 : 0 });
      });
    });
    return new Chart(canvas, {
      type: 'scatter',
      data: { datasets },
      options: Object.assign({}, base, {
        scales: { x: axis(d.axis), y: axis(d.metric) },
      }),
    });
  }

  const kinds = { trace: traceChart, front: frontChart, sweep: sweepChart };
  document.querySelectorAll('canvas.ipbench-chart').forEach((canvas) => {
    const d = data[canvas.dataset.source];
    const draw = kinds[canvas.dataset.kind];
    if (!d || !draw) {
      console.error('ipbench report: no data or no drawing for chart ' + canvas.id);
      return;
    }
    draw(canvas, d);
  });
  window.ipbenchReady = true;
})();
