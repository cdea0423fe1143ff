(function () {
  "use strict";
  const trial = JSON.parse(document.getElementById("rmp-trial").textContent);
  const commands = JSON.parse(document.getElementById("rmp-commands").textContent);
  const viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  window.viewer = viewer;
  for (const encoded of commands) {
    const text = atob(encoded);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    viewer.handle_command_bytearray(bytes);
  }
  const caption = document.getElementById("rmp-caption");
  const lastFrame = trial.frame_count - 1;
  function clipTime() {
    const actions = viewer.animator.actions;
    return actions.length ? actions[0].time : 0.0;
  }
  function describe(time_s) {
    const k = Math.min(lastFrame, Math.max(0, Math.round((time_s - trial.start_s) * trial.fps)));
    const strategy = trial.strategy_names[trial.strategy_codes[k]] || "";
    const eps = 1e-9;
    const miis = trial.mii_times_s.filter(t => t <= time_s + eps).length;
    const falls = trial.fall_times_s.filter(t => t <= time_s + eps).length;
    const flagged = trial.mii_times_s.some(
      t => t <= time_s + eps && time_s < t + trial.mii_flash_s);
    let text = trial.title + "\n" + "t = " + time_s.toFixed(2) + " s   strategy: " + strategy
      + "   MII: " + miis;
    if (falls > 0) text += "   falls: " + falls;
    return {text: text, flagged: flagged};
  }
  function drawCaption(time_s) {
    const state = describe(time_s);
    caption.textContent = state.text;
    caption.classList.toggle("mii", state.flagged);
  }
  function tick() {
    drawCaption(trial.start_s + clipTime());
    requestAnimationFrame(tick);
  }
  function nextFrames(count) {
    return new Promise(resolve => {
      const step = () => (count-- > 0 ? requestAnimationFrame(step) : resolve(true));
      step();
    });
  }
  window.rmpScene = {
    frameCount: trial.frame_count,
    startS: trial.start_s,
    fps: trial.fps,
    seek: function (time_s) {
      viewer.animator.pause();
      viewer.animator.seek(time_s - trial.start_s);
      drawCaption(time_s);
      viewer.set_3d_pane_size();
      viewer.render();
      return nextFrames(2);
    },
    capture: function () {
      viewer.gui.domElement.style.display = "none";
      return true;
    },
  };
  const match = /(?:^#|&)t=([-0-9.eE+]+)/.exec(window.location.hash);
  if (match) {
    requestAnimationFrame(() => window.rmpScene.seek(parseFloat(match[1])));
  }
  requestAnimationFrame(tick);
  window.rmpScene.ready = true;
})();
