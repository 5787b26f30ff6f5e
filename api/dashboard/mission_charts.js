// The selected mission's charts: the force held during the cure against the
// request's reference and the resin's window, and the phase timeline.
'use strict';

(function () {
  const kForce = 'force';

  class ForcePlot {
    constructor(canvas) {
      this.missionId = null;
      this.lastTime = null;
      this.chart = new Chart(canvas, {
        type: 'scatter',
        data: {
          datasets: [
            { label: kForce, data: [], showLine: true, borderColor: '#1f6fb2', backgroundColor: '#1f6fb2',
              borderWidth: 1.5, pointRadius: 1.5, tension: 0 },
            { label: 'reference', data: [], showLine: true, borderColor: '#2e7d32', borderDash: [6, 4],
              borderWidth: 1.5, pointRadius: 0 },
            { label: 'window min', data: [], showLine: true, borderColor: 'rgba(178, 106, 0, 0.7)',
              borderWidth: 1, pointRadius: 0 },
            { label: 'window max', data: [], showLine: true, borderColor: 'rgba(178, 106, 0, 0.7)',
              backgroundColor: 'rgba(178, 106, 0, 0.08)', fill: '-1', borderWidth: 1, pointRadius: 0 },
          ],
        },
        options: {
          animation: false,
          maintainAspectRatio: false,
          scales: {
            x: { type: 'linear', min: 0, max: 1, title: { display: true, text: 's into the cure' } },
            y: { type: 'linear', min: 0, title: { display: true, text: 'N along the normal' } },
          },
          plugins: { legend: { position: 'bottom', labels: { boxWidth: 12 } } },
        },
      });
    }

    // A new mission: no samples, its reference, the resin's window, its cure length.
    reset(missionId, referenceN, windowN, cureS) {
      this.missionId = missionId;
      this.lastTime = null;
      this.cureS = cureS > 0 ? cureS : 1;
      const datasets = this.chart.data.datasets;
      datasets[0].data = [];
      datasets[1].label = referenceN !== null ? `reference ${referenceN} N` : 'reference';
      datasets[1].referenceN = referenceN;
      datasets[2].windowN = windowN ? windowN.min : null;
      datasets[3].windowN = windowN ? windowN.max : null;
      if (windowN) {
        datasets[2].label = `window ${windowN.min} N`;
        datasets[3].label = `window ${windowN.max} N`;
      }
      this.chart.options.scales.y.max = windowN ? windowN.max * 1.1 : undefined;
      this.layOut();
    }

    // One measured force at `timeS` seconds after the cure started; a repeat of
    // the last time (the fleet has not reported since) is dropped.
    addSample(timeS, forceN) {
      if (!Number.isFinite(timeS) || !Number.isFinite(forceN)) return;
      if (this.lastTime !== null && timeS <= this.lastTime) return;
      this.lastTime = timeS;
      this.chart.data.datasets[0].data.push({ x: timeS, y: forceN });
      this.layOut();
    }

    layOut() {
      const datasets = this.chart.data.datasets;
      const span = Math.max(this.cureS || 1, this.lastTime || 0);
      this.chart.options.scales.x.max = span;
      const line = (value) => (value === null || value === undefined ? [] : [{ x: 0, y: value }, { x: span, y: value }]);
      datasets[1].data = line(datasets[1].referenceN);
      datasets[2].data = line(datasets[2].windowN);
      datasets[3].data = line(datasets[3].windowN);
      this.chart.update('none');
    }

    // Drops the samples after `timeS` (the cure ended there: a later one was read before the page knew).
    trimAfter(timeS) {
      const data = this.chart.data.datasets[0].data;
      const kept = data.filter((point) => point.x <= timeS);
      if (kept.length === data.length) return;
      this.chart.data.datasets[0].data = kept;
      this.layOut();
    }

    sampleCount() {
      return this.chart.data.datasets[0].data.length;
    }
  }

  const kPhaseColours = {
    preflight: '#90a4ae', spray: '#ef6c00', detect: '#8e24aa', approach: '#1e88e5',
    contact: '#00897b', cure: '#2e7d32', detach: '#6d4c41', paused: '#fbc02d',
  };

  class PhaseTimeline {
    constructor(canvas) {
      this.chart = new Chart(canvas, {
        type: 'bar',
        data: { labels: [], datasets: [{ label: 'phases', data: [], backgroundColor: [], borderSkipped: false,
          barPercentage: 0.8, categoryPercentage: 0.9 }] },
        options: {
          animation: false,
          maintainAspectRatio: false,
          indexAxis: 'y',
          scales: { x: { type: 'linear', title: { display: true, text: 'mission time (s)' } } },
          plugins: {
            legend: { display: false },
            tooltip: {
              callbacks: {
                label: (item) => {
                  const [start, end] = item.raw;
                  return `${start.toFixed(1)} – ${end.toFixed(1)} s (${(end - start).toFixed(1)} s)`;
                },
              },
            },
          },
        },
      });
    }

    // The mission view's phases and pauses; an open one runs to `now_s`.
    show(view) {
      const labels = [];
      const bars = [];
      const colours = [];
      const now = view.now_s;
      for (const phase of view.phases || []) {
        labels.push(phase.name);
        bars.push([phase.start_s, phase.end_s === null || phase.end_s === undefined ? now : phase.end_s]);
        colours.push(kPhaseColours[phase.name] || '#78909c');
      }
      (view.pauses || []).forEach((pause, i) => {
        labels.push(`paused ${i + 1} (${pause.state})`);
        bars.push([pause.start_s, pause.end_s === null || pause.end_s === undefined ? now : pause.end_s]);
        colours.push(kPhaseColours.paused);
      });
      this.chart.data.labels = labels;
      this.chart.data.datasets[0].data = bars;
      this.chart.data.datasets[0].backgroundColor = colours;
      this.chart.update('none');
    }
  }

  window.BondlineMissionCharts = { ForcePlot, PhaseTimeline, kForce };
})();
