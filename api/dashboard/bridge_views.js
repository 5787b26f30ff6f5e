// The top and side views of the bridge (GET /v1/world) with the sites and the
// vehicles' live positions (GET /v1/fleet), as Chart.js scatter charts: each
// bridge element is the outline of its box projected on the view's plane.
'use strict';

(function () {
  // v rotated by the unit quaternion [w, x, y, z].
  function rotate(q, v) {
    const [w, x, y, z] = q;
    const u = [x, y, z];
    const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const uv = cross(u, v);
    const uuv = cross(u, uv);
    return [0, 1, 2].map((i) => v[i] + 2 * (w * uv[i] + uuv[i]));
  }

  function boxCorners(element) {
    const corners = [];
    for (const sx of [-0.5, 0.5]) {
      for (const sy of [-0.5, 0.5]) {
        for (const sz of [-0.5, 0.5]) {
          const local = [sx * element.size[0], sy * element.size[1], sz * element.size[2]];
          const turned = rotate(element.orientation_wxyz, local);
          corners.push([0, 1, 2].map((i) => element.center[i] + turned[i]));
        }
      }
    }
    return corners;
  }

  // Andrew's monotone chain: the hull of 2-D points, counter-clockwise, closed.
  function convexHull(points) {
    const sorted = points.slice().sort((a, b) => a.x - b.x || a.y - b.y);
    const turn = (o, a, b) => (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    const lower = [];
    for (const p of sorted) {
      while (lower.length >= 2 && turn(lower[lower.length - 2], lower[lower.length - 1], p) <= 0) lower.pop();
      lower.push(p);
    }
    const upper = [];
    for (let i = sorted.length - 1; i >= 0; i -= 1) {
      const p = sorted[i];
      while (upper.length >= 2 && turn(upper[upper.length - 2], upper[upper.length - 1], p) <= 0) upper.pop();
      upper.push(p);
    }
    const hull = lower.slice(0, -1).concat(upper.slice(0, -1));
    if (hull.length > 0) hull.push(hull[0]);
    return hull;
  }

  function rgb(color, alpha) {
    // The world's colours are linear RGB; the screen wants sRGB.
    const encode = (c) => Math.round(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055));
    const [r, g, b] = (color || [0.6, 0.6, 0.6]).map((c) => encode(Math.min(1, Math.max(0, c))));
    return `rgba(${r}, ${g}, ${b}, ${alpha})`;
  }

  const vehicleColours = { manipulator: '#1f6fb2', sprayer: '#c2410c' };

  // Names beside the points of the datasets that ask for it (`labels: true`).
  const pointLabels = {
    id: 'bondlinePointLabels',
    afterDatasetsDraw(chart) {
      const context = chart.ctx;
      context.save();
      context.font = '11px system-ui, sans-serif';
      chart.data.datasets.forEach((dataset, index) => {
        if (!dataset.labels || !chart.isDatasetVisible(index)) return;
        const meta = chart.getDatasetMeta(index);
        meta.data.forEach((point, i) => {
          const name = dataset.data[i] && dataset.data[i].name;
          if (!name) return;
          context.fillStyle = dataset.borderColor;
          context.fillText(name, point.x + 7, point.y + (dataset.labelBelow ? 14 : -7));
        });
      });
      context.restore();
    },
  };

  class BridgeView {
    // `axes`: the world axes shown across and up, e.g. [0, 1] (top) or [0, 2] (side).
    constructor(canvas, axes, axisTitles) {
      this.canvas = canvas;
      this.axes = axes;
      this.axisTitles = axisTitles;
      this.chart = null;
      this.vehicleTypes = {};
    }

    project(point) {
      return { x: point[this.axes[0]], y: point[this.axes[1]] };
    }

    // Draws the static scene; keeps the scales at one metre per metre on both axes.
    showWorld(world) {
      const datasets = [];
      const extent = { minX: Infinity, maxX: -Infinity, minY: Infinity, maxY: -Infinity };
      const include = (p) => {
        extent.minX = Math.min(extent.minX, p.x);
        extent.maxX = Math.max(extent.maxX, p.x);
        extent.minY = Math.min(extent.minY, p.y);
        extent.maxY = Math.max(extent.maxY, p.y);
      };
      // Largest first, so that smaller elements stay visible on top of the deck.
      const elements = world.bridge.slice().sort((a, b) => b.size[0] * b.size[1] * b.size[2] - a.size[0] * a.size[1] * a.size[2]);
      for (const element of elements) {
        const outline = convexHull(boxCorners(element).map((corner) => this.project(corner)));
        outline.forEach(include);
        datasets.push({
          label: element.name,
          kind: 'bridge',
          data: outline,
          showLine: true,
          fill: 'shape',
          borderColor: rgb(element.color, 0.9),
          backgroundColor: rgb(element.color, 0.35),
          borderWidth: 1,
          pointRadius: 0,
          tension: 0,
        });
      }
      // The ground line in the side view.
      if (this.axes[1] === 2) include({ x: extent.minX, y: 0 });
      const sites = world.sites.map((site) => Object.assign(this.project(site.point), { name: site.name }));
      sites.forEach(include);
      datasets.push({
        label: 'sites',
        kind: 'sites',
        labels: true,
        labelBelow: true,
        data: sites,
        pointStyle: 'crossRot',
        pointRadius: 6,
        borderColor: '#6a1b9a',
        backgroundColor: '#6a1b9a',
        borderWidth: 2,
      });
      for (const site of world.sites) {
        const from = this.project(site.point);
        const to = this.project(site.point.map((value, i) => value + site.normal[i]));
        datasets.push({
          label: `${site.name} normal`,
          kind: 'normal',
          data: [from, to],
          showLine: true,
          borderColor: 'rgba(106, 27, 154, 0.6)',
          borderWidth: 1.5,
          pointRadius: 0,
        });
      }
      for (const vehicle of world.vehicles) {
        this.vehicleTypes[vehicle.vehicle_id] = vehicle.type;
        include(this.project(vehicle.start_position));
      }
      datasets.push({
        label: 'vehicles',
        kind: 'vehicles',
        labels: true,
        data: world.vehicles.map((vehicle) =>
          Object.assign(this.project(vehicle.start_position), { name: vehicle.vehicle_id })),
        pointRadius: 6,
        pointStyle: 'circle',
        borderColor: '#0d47a1',
        backgroundColor: world.vehicles.map((vehicle) => vehicleColours[vehicle.type] || '#0d47a1'),
      });
      const pad = 1.0;
      const width = extent.maxX - extent.minX + 2 * pad;
      const height = extent.maxY - extent.minY + 2 * pad;
      const scale = (min, span, title) => ({
        type: 'linear',
        min: min - pad,
        max: min - pad + span,
        title: { display: true, text: title },
        ticks: { maxTicksLimit: 8 },
      });
      if (this.chart) this.chart.destroy();
      this.chart = new Chart(this.canvas, {
        type: 'scatter',
        data: { datasets },
        options: {
          animation: false,
          aspectRatio: Math.max(0.6, Math.min(4, width / height)),
          scales: {
            x: scale(extent.minX, width, this.axisTitles[0]),
            y: scale(extent.minY, height, this.axisTitles[1]),
          },
          plugins: {
            legend: { display: false },
            tooltip: {
              callbacks: {
                label: (item) => {
                  const name = item.raw.name || item.dataset.label;
                  return `${name}: (${item.raw.x.toFixed(2)}, ${item.raw.y.toFixed(2)}) m`;
                },
              },
            },
          },
        },
        plugins: [pointLabels],
      });
    }

    // The vehicles where the fleet last saw them (their start until they report).
    showVehicles(vehicles) {
      if (!this.chart) return;
      const dataset = this.chart.data.datasets.find((candidate) => candidate.kind === 'vehicles');
      const points = [];
      const colours = [];
      for (const vehicle of vehicles) {
        if (!vehicle.state) continue;
        points.push(Object.assign(this.project(vehicle.state.pose.position), { name: vehicle.vehicle_id }));
        const colour = vehicle.health === 'alive' ? vehicleColours[this.vehicleTypes[vehicle.vehicle_id]] : '#9e9e9e';
        colours.push(colour || '#0d47a1');
      }
      if (points.length === 0) return;
      dataset.data = points;
      dataset.backgroundColor = colours;
      this.chart.update('none');
    }
  }

  window.BondlineBridgeViews = { BridgeView, convexHull, boxCorners, rotate };
})();
