// The Bondline dashboard: missions, the selected mission's progress and force,
// the bridge with the fleet, and the mission commands, over the service's own
// API (docs/API.md). Live updates: the event streams (/v1/events for the list,
// /v1/missions/{id}/events for the selected mission's state path) say when
// something changed; the fleet (positions, force, battery) and the selected
// mission's countdown are read every kPollPeriodMs. Nothing leaves this origin.
'use strict';

(function () {
  const kPollPeriodMs = 250;
  const kHealthEveryTicks = 4;
  const kListEveryTicks = 4;  // the list's cure countdowns between events
  const kEventTypes = ['mission.submitted', 'mission.state', 'mission.command', 'mission.progress',
    'mission.finished', 'mission.interrupted', 'mission.result'];
  const byId = (id) => document.getElementById(id);

  const state = {
    world: null,
    missions: [],
    fleet: [],
    selectedId: null,
    view: null,
    listDirty: true,
    viewDirty: false,
    globalStream: null,
    missionStream: null,
    missionEnded: false,  // the selected mission's stream carried its end
    ticks: 0,
    // Answers can arrive out of order (several connections): each read or
    // command is numbered when sent, and an answer older than the one shown is dropped.
    sent: 0,
    viewShown: 0,
    listShown: 0,
  };
  let forcePlot = null;
  let phaseTimeline = null;
  let topView = null;
  let sideView = null;

  // --- the API ---

  function bearerToken() {
    return byId('token').value.trim();
  }

  // Never throws: a network failure is status 0 with the reason as the message.
  async function callApi(method, path, body) {
    const headers = { Accept: 'application/json' };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    const token = bearerToken();
    if (token) headers.Authorization = `Bearer ${token}`;
    try {
      const response = await fetch(path, {
        method, headers, cache: 'no-store', body: body === undefined ? undefined : JSON.stringify(body),
      });
      const text = await response.text();
      let data = null;
      if (text) {
        try {
          data = JSON.parse(text);
        } catch (error) {
          data = { message: text };
        }
      }
      return { status: response.status, ok: response.ok, data };
    } catch (error) {
      return { status: 0, ok: false, data: { error: 'unreachable', message: String(error) } };
    }
  }

  // An API error as the page shows it: the message and every field with its reason.
  function showResult(element, ok, message, fields) {
    element.className = `result ${ok ? 'ok' : 'error'}`;
    element.replaceChildren(document.createTextNode(message));
    if (fields && fields.length > 0) {
      const list = document.createElement('ul');
      for (const field of fields) {
        const item = document.createElement('li');
        item.textContent = `${field.field}: ${field.reason}`;
        list.append(item);
      }
      element.append(list);
    }
  }

  function showFailure(element, reply, what) {
    const data = reply.data || {};
    const status = reply.status ? `${reply.status} ` : '';
    showResult(element, false, `${what}: ${status}${data.message || data.error || 'failed'}`, data.fields);
  }

  // --- formatting ---

  const seconds = (value) => (Number.isFinite(value) ? value.toFixed(1) : '–');
  const isNumber = (value) => typeof value === 'number' && Number.isFinite(value);

  function cell(text, className) {
    const element = document.createElement('td');
    element.textContent = text;
    if (className) element.className = className;
    return element;
  }

  // --- the mission list ---

  function renderMissions() {
    const body = document.querySelector('#mission-table tbody');
    const rows = state.missions.map((mission) => {
      const row = document.createElement('tr');
      row.dataset.id = mission.id;
      if (mission.id === state.selectedId) row.className = 'selected';
      const site = mission.site === null || mission.site === undefined ? '–'
        : typeof mission.site === 'string' ? mission.site : 'point';
      const inCure = typeof mission.state === 'string' && mission.state.startsWith('cure');
      row.append(cell(mission.id), cell(mission.state), cell(site),
        cell(inCure ? `${seconds(mission.cure_remaining_s)} s` : '–'));
      row.addEventListener('click', () => selectMission(mission.id));
      return row;
    });
    body.replaceChildren(...rows);
    byId('mission-list-empty').hidden = state.missions.length > 0;
  }

  async function refreshMissions() {
    state.listDirty = false;
    const sent = ++state.sent;
    const reply = await callApi('GET', '/v1/missions');
    if (!reply.ok) {
      state.listDirty = true;
      return;
    }
    if (sent < state.listShown) return;
    state.listShown = sent;
    state.missions = reply.data.missions || [];
    renderMissions();
    if (state.selectedId === null && state.missions.length > 0) {
      const running = state.missions.filter((mission) => mission.outcome === 'in_progress');
      const chosen = running.length > 0 ? running[running.length - 1] : state.missions[state.missions.length - 1];
      selectMission(chosen.id);
    }
  }

  // --- the selected mission ---

  function appendStatePath(event) {
    const data = event.data || {};
    let text = null;
    if (event.type === 'mission.submitted') text = 'submitted';
    if (event.type === 'mission.state') text = `${data.from} → ${data.to}`;
    if (event.type === 'mission.command') text = `command: ${data.command}${data.reason ? ` (${data.reason})` : ''}`;
    if (event.type === 'mission.finished') text = `finished: ${data.outcome}${data.reason ? ` (${data.reason})` : ''}`;
    if (event.type === 'mission.interrupted') text = `interrupted: ${data.reason || ''}`;
    if (text === null) return;
    const item = document.createElement('li');
    const time = document.createElement('span');
    time.className = 'time';
    time.textContent = `${seconds(event.time_s)} s`;
    item.append(time, document.createTextNode(text));
    item.dataset.type = event.type;
    byId('state-path').append(item);
  }

  // With a token, an event stream is opened with a single-use stream ticket
  // (an EventSource cannot send the Authorization header, and under
  // `serve --protect-reads` the streams need it). Without one, the plain URL.
  async function streamUrl(path) {
    if (!bearerToken()) return path;
    const reply = await callApi('POST', '/v1/stream-tickets');
    if (!reply.ok || !reply.data || !reply.data.ticket) return path;  // the stream's 401 then shows
    return `${path}${path.includes('?') ? '&' : '?'}ticket=${encodeURIComponent(reply.data.ticket)}`;
  }

  // A ticket opens its stream once: when the browser's own reconnect is
  // refused (the stream is CLOSED), open it again with a new ticket, after
  // the last event seen.
  function reopenWhenClosed(stream, reopen) {
    stream.addEventListener('error', () => {
      if (stream.readyState === EventSource.CLOSED) window.setTimeout(reopen, 1000);
    });
  }

  async function followMission(id, afterId = 0) {
    if (state.missionStream) state.missionStream.close();
    state.missionStream = null;
    state.missionEnded = false;
    const url = await streamUrl(`/v1/missions/${encodeURIComponent(id)}/events?after=${afterId}`);
    if (state.selectedId !== id) return;  // another mission was chosen meanwhile
    const stream = new EventSource(url);
    let lastId = afterId;
    for (const type of kEventTypes) {
      stream.addEventListener(type, (message) => {
        if (state.selectedId !== id) return;
        if (message.lastEventId) lastId = Number(message.lastEventId);
        const event = JSON.parse(message.data);
        appendStatePath(event);
        if (type === 'mission.finished' || type === 'mission.interrupted') state.missionEnded = true;
        state.viewDirty = true;
      });
    }
    // A mission's stream closes after its last event: do not reconnect then.
    stream.addEventListener('error', () => {
      if (state.missionEnded) stream.close();
    });
    reopenWhenClosed(stream, () => {
      if (state.selectedId === id && !state.missionEnded && state.missionStream === stream) followMission(id, lastId);
    });
    state.missionStream = stream;
  }

  function selectMission(id) {
    if (state.selectedId === id) return;
    state.selectedId = id;
    state.view = null;
    byId('selected-id').textContent = id;
    byId('state-path').replaceChildren();
    byId('command-result').replaceChildren();
    byId('cure-result').textContent = '';
    forcePlot.reset(id, null, null, 1);
    renderMissions();
    followMission(id);
    state.viewDirty = true;
  }

  function forceWindow() {
    const bond = state.world && state.world.bond;
    return bond ? { min: bond.force_min_n, max: bond.force_max_n } : null;
  }

  // `sent`: the number of the read or command that answered it.
  function renderView(view, sent) {
    const firstView = state.view === null || state.view.id !== view.id;
    if (!firstView && (sent < state.viewShown || view.now_s < state.view.now_s)) return;
    state.viewShown = sent;
    state.view = view;
    const request = view.request || {};
    if (firstView) forcePlot.reset(view.id, isNumber(request.force_n) ? request.force_n : null, forceWindow(), request.cure_s);
    byId('mission-state').textContent = view.state;
    byId('mission-outcome').textContent = view.outcome;
    byId('mission-reason').textContent = view.reason || '';
    const inProgress = view.outcome === 'in_progress';
    byId('pause-button').disabled = !(inProgress && view.state !== 'queued' && view.state !== 'paused');
    byId('resume-button').disabled = view.state !== 'paused';
    byId('abort-button').disabled = !inProgress;

    const progress = view.progress || {};
    byId('cure-progress').value = isNumber(progress.cure_done_fraction) ? progress.cure_done_fraction : 0;
    const paused = view.state === 'paused' && String(view.paused_in).startsWith('cure');
    const percent = isNumber(progress.cure_done_fraction) ? Math.round(100 * progress.cure_done_fraction) : 0;
    byId('cure-countdown').textContent =
      `${seconds(progress.cure_remaining_s)} s of ${seconds(progress.cure_s)} s left (${percent} % done)${paused ? ', paused' : ''}`;
    const result = view.result;
    if (result && result.cure) {
      const cure = result.cure;
      byId('cure-result').textContent = `held ${seconds(cure.force_mean_n)} N on average (std ${cure.force_std_n !== undefined
        ? cure.force_std_n.toFixed(2) : '–'} N, ${seconds(cure.force_min_n)}–${seconds(cure.force_max_n)} N)` +
        `${result.bond !== undefined ? `; bond: ${result.bond}` : ''}`;
    }
    phaseTimeline.show(view);
    const cure = (view.phases || []).find((phase) => phase.name === 'cure');
    if (cure && isNumber(cure.end_s) && view.cure && isNumber(view.cure.start_s)) {
      forcePlot.trimAfter(cure.end_s - view.cure.start_s);
    }
  }

  async function refreshView() {
    const id = state.selectedId;
    state.viewDirty = false;
    const sent = ++state.sent;
    const reply = await callApi('GET', `/v1/missions/${encodeURIComponent(id)}`);
    if (id !== state.selectedId) return;
    if (reply.ok) renderView(reply.data, sent);
    else state.viewDirty = true;
  }

  function viewLive() {
    return state.view !== null && state.view.outcome === 'in_progress';
  }

  // --- the fleet ---

  function renderFleet() {
    const rows = state.fleet.map((vehicle) => {
      const row = document.createElement('tr');
      const s = vehicle.state;
      const battery = s && s.battery;
      row.append(cell(vehicle.vehicle_id), cell(vehicle.health, `health-${vehicle.health}`),
        cell(isNumber(vehicle.last_heard_s) ? `${seconds(vehicle.last_heard_s)} s` : 'never'),
        cell(battery ? `${Math.round(100 * battery.state_of_charge)} %` : '–'),
        cell(battery ? `${Math.round(battery.remaining_flight_time_s)} s` : '–'),
        cell(s ? s.active_skill : '–'), cell(vehicle.allocated_to || '–'),
        cell(s ? (s.in_contact ? 'yes' : 'no') : '–'));
      row.dataset.vehicle = vehicle.vehicle_id;
      return row;
    });
    document.querySelector('#fleet-table tbody').replaceChildren(...rows);
    const heard = state.fleet.map((vehicle) => vehicle.last_heard_s).filter(isNumber);
    if (heard.length > 0) byId('mission-time').textContent = seconds(Math.max(...heard));
  }

  // The force the manipulator presses along the site's normal, while the
  // selected mission cures (or is paused in its cure, still holding).
  function sampleForce() {
    const view = state.view;
    if (!view || view.outcome !== 'in_progress') return;
    const inCure = String(view.state).startsWith('cure') || String(view.paused_in).startsWith('cure');
    const cureStart = view.cure && isNumber(view.cure.start_s) ? view.cure.start_s : null;
    const normal = view.request && view.request.site && view.request.site.normal;
    if (!inCure || cureStart === null || !Array.isArray(normal)) return;
    const duty = (view.vehicles || []).find((candidate) => candidate.role === 'manipulator');
    const manipulatorId = duty ? duty.vehicle_id : view.request.manipulator;
    const vehicle = state.fleet.find((candidate) => candidate.vehicle_id === manipulatorId);
    if (!vehicle || !vehicle.state || vehicle.allocated_to !== view.id || !isNumber(vehicle.last_heard_s)) return;
    const force = vehicle.state.filtered_force_world;
    // The sensor pushes into the surface: the force on it is along -normal.
    const along = -(force[0] * normal[0] + force[1] * normal[1] + force[2] * normal[2]);
    forcePlot.addSample(vehicle.last_heard_s - cureStart, along);
  }

  async function refreshFleet() {
    const reply = await callApi('GET', '/v1/fleet');
    if (!reply.ok) return;
    state.fleet = reply.data.vehicles || [];
    renderFleet();
    topView.showVehicles(state.fleet);
    sideView.showVehicles(state.fleet);
  }

  // --- the service ---

  function showServiceStatus(text, kind) {
    const badge = byId('service-status');
    badge.textContent = text;
    badge.className = `badge ${kind}`;
  }

  async function refreshHealth() {
    const reply = await callApi('GET', '/v1/health');
    if (reply.status === 0) showServiceStatus('unreachable', 'bad');
    else if (reply.ok && reply.data.status === 'ok') showServiceStatus('ok', 'ok');
    else if (reply.ok) showServiceStatus(`degraded: ${reply.data.journal ? reply.data.journal.error : ''}`, 'warn');
    else showServiceStatus((reply.data && reply.data.message) || `HTTP ${reply.status}`, 'warn');
    return reply;
  }

  async function followAllMissions(afterId) {
    const stream = new EventSource(await streamUrl(`/v1/events?after=${afterId}`));
    let lastId = afterId;
    reopenWhenClosed(stream, () => followAllMissions(lastId));
    const badge = byId('stream-status');
    stream.addEventListener('open', () => {
      badge.textContent = 'events: live';
      badge.className = 'badge ok';
    });
    stream.addEventListener('error', () => {
      badge.textContent = 'events: reconnecting';
      badge.className = 'badge warn';
    });
    for (const type of kEventTypes) {
      stream.addEventListener(type, (message) => {
        if (message.lastEventId) lastId = Number(message.lastEventId);
        const event = JSON.parse(message.data);
        state.listDirty = true;
        if (event.mission_id === state.selectedId) state.viewDirty = true;
      });
    }
    state.globalStream = stream;
  }

  async function showWorld() {
    const reply = await callApi('GET', '/v1/world');
    if (!reply.ok) {
      byId('world-note').textContent = 'This service describes no world.';
      return;
    }
    state.world = reply.data;
    topView.showWorld(state.world);
    sideView.showWorld(state.world);
    const select = document.querySelector('#submit-form select[name=site]');
    select.replaceChildren(...state.world.sites.map((site) => {
      const option = document.createElement('option');
      option.value = site.name;
      option.textContent = site.name;
      option.title = site.description;
      return option;
    }));
    const bond = state.world.bond;
    byId('world-note').textContent = `Resin: ${bond.force_min_n}–${bond.force_max_n} N for ${bond.cure_s} s, ` +
      `worklife ${bond.worklife_s} s.`;
  }

  // --- the controls ---

  function numberOrText(text) {
    const value = Number(text);
    return text.trim() !== '' && Number.isFinite(value) ? value : text;
  }

  async function submitMission(event) {
    event.preventDefault();
    const form = event.target;
    const fields = new FormData(form);
    const body = {};
    if (String(fields.get('id')).trim()) body.id = String(fields.get('id')).trim();
    body.site = fields.get('site');
    for (const name of ['force_n', 'cure_s', 'worklife_s']) body[name] = numberOrText(String(fields.get(name)));
    body.sensor = String(fields.get('sensor'));
    const output = byId('submit-result');
    byId('submit-button').disabled = true;
    const sent = ++state.sent;
    const reply = await callApi('POST', '/v1/missions', body);
    byId('submit-button').disabled = false;
    if (reply.status !== 201) {
      showFailure(output, reply, 'refused');
      return;
    }
    showResult(output, true, `submitted ${reply.data.id} (${reply.data.state})`);
    state.listDirty = true;
    selectMission(reply.data.id);
    renderView(reply.data, sent);
  }

  async function commandMission(command) {
    const id = state.selectedId;
    if (id === null) return;
    const output = byId('command-result');
    let body;
    if (command === 'abort') {
      const reason = byId('abort-reason').value.trim();
      if (reason) body = { reason };
    }
    const sent = ++state.sent;
    const reply = await callApi('POST', `/v1/missions/${encodeURIComponent(id)}/${command}`, body);
    if (!reply.ok) {
      showFailure(output, reply, `${command} refused`);
      return;
    }
    showResult(output, true, `${command}: ${id} is ${reply.data.state}`);
    state.listDirty = true;
    if (id === state.selectedId) renderView(reply.data, sent);
  }

  // --- the loop ---

  async function tick() {
    try {
      if (state.ticks % kHealthEveryTicks === 0) await refreshHealth();
      state.ticks += 1;
      const reads = [refreshFleet()];
      const listLive = state.ticks % kListEveryTicks === 0 &&
        state.missions.some((mission) => mission.outcome === 'in_progress');
      if (state.listDirty || listLive) reads.push(refreshMissions());
      if (state.selectedId !== null && (state.viewDirty || viewLive())) reads.push(refreshView());
      await Promise.all(reads);
      sampleForce();  // the fleet against the view read with it
    } finally {
      window.setTimeout(tick, kPollPeriodMs);
    }
  }

  async function start() {
    const charts = window.BondlineMissionCharts;
    forcePlot = new charts.ForcePlot(byId('force-chart'));
    phaseTimeline = new charts.PhaseTimeline(byId('phase-chart'));
    topView = new window.BondlineBridgeViews.BridgeView(byId('top-view'), [0, 1], ['x (m)', 'y (m)']);
    sideView = new window.BondlineBridgeViews.BridgeView(byId('side-view'), [0, 2], ['x (m)', 'z (m)']);

    const token = byId('token');
    token.value = window.sessionStorage.getItem('bondline-token') || '';
    token.addEventListener('input', () => window.sessionStorage.setItem('bondline-token', token.value.trim()));
    byId('submit-form').addEventListener('submit', submitMission);
    byId('pause-button').addEventListener('click', () => commandMission('pause'));
    byId('resume-button').addEventListener('click', () => commandMission('resume'));
    byId('abort-button').addEventListener('click', () => commandMission('abort'));

    await showWorld();
    // The list is read after the event id it is current to: events past it mark it stale.
    const health = await refreshHealth();
    const afterId = health.ok && health.data.journal ? health.data.journal.last_event_id : 0;
    followAllMissions(afterId);
    await tick();
  }

  window.bondlineDashboard = {
    state,
    forceSamples: () => (forcePlot ? forcePlot.sampleCount() : 0),
  };
  document.addEventListener('DOMContentLoaded', () => {
    start();
  });
})();
