// Inserted last into a page under test (replay_test.cpp): uses the first replay as a user would
// (drag the time slider into the walk, Play, wait until it moves twice, Pause) and writes what it saw into <pre id="replay-test">
// as JSON, for `chromium --dump-dom` to hand back: the canvas's content after the scrub and at two
// moments of play, the replay times, and the errors replay_errors.js recorded.
(function () {
  var result = { errors: window.gaitgenTestErrors, steps: [] };
  function record() {
    var out = document.createElement('pre');
    out.id = 'replay-test';
    out.textContent = JSON.stringify(result);
    document.body.appendChild(out);
  }
  var section = document.querySelector('.gaitgen-replay');
  var canvas = section && section.querySelector('.replay-view canvas');
  result.canvas = !!canvas;
  if (!canvas) { record(); return; }
  var slider = section.querySelector('.replay-scrub'), button = section.querySelector('.replay-play');
  // The canvas's pixels (the renderer keeps its drawing buffer), with how many distinct colours
  // they hold (a blank canvas holds one).
  function grab(name) {
    var c = document.createElement('canvas');
    c.width = canvas.width;
    c.height = canvas.height;
    var g = c.getContext('2d');
    g.drawImage(canvas, 0, 0);
    var d = g.getImageData(0, 0, c.width, c.height).data, colours = {}, count = 0;
    for (var i = 0; i < d.length; i += 4) {
      var key = (d[i] >> 3) + ',' + (d[i + 1] >> 3) + ',' + (d[i + 2] >> 3);
      if (!colours[key]) { colours[key] = true; ++count; }
    }
    var step = { name: name, time: parseFloat(slider.value), button: button.textContent, colours: count, width: c.width, height: c.height };
    result.steps.push(step);
    return d;
  }
  function changed(a, b) {
    var n = 0;
    for (var i = 0; i < a.length; i += 4)
      if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) ++n;
    return n;
  }
  // Calls `then` once `ready()` holds, polling every 200 ms for at most 25 s (of the page's time,
  // which the test runs as virtual time), so a loaded machine's slow frames do not fail it.
  function when(ready, then, tries) {
    if (tries === undefined) tries = 125;
    if (ready() || tries <= 0) then();
    else setTimeout(function () { when(ready, then, tries - 1); }, 200);
  }
  function time() { return parseFloat(slider.value); }
  try {
    var before = grab('loaded');
    // Into the walk first (its start is the robot standing), then play from there.
    slider.value = String(0.4 * parseFloat(slider.max));
    slider.dispatchEvent(new Event('input'));
    var scrubbed = grab('scrubbed'), t0 = time();
    button.click();
    when(function () { return time() > t0; }, function () {
      try {
        var first = grab('playing-1'), t1 = time();
        when(function () { return time() > t1 + 0.2; }, function () {
          try {
            var second = grab('playing-2');  // at least 0.2 s of the walk later (or 25 s of waiting)
            button.click();
            grab('paused');
            result.changed_by_scrub = changed(before, scrubbed);
            result.changed_while_playing = changed(first, second);
            result.duration = parseFloat(slider.max);
          } catch (e) { result.exception = String(e); }
          record();
        });
      } catch (e) { result.exception = String(e); record(); }
    });
  } catch (e) { result.exception = String(e); record(); }
})();
