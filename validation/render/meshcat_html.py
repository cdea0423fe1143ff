"""A self-contained HTML file that plays a :class:`~validation.render.scene.Scene` offline.

The file holds, inline:

1. meshcat's viewer (``main.min.js`` from the installed ``meshcat`` pip package — three.js,
   msgpack and the viewer; nothing is fetched from a network);
2. the scene's meshcat commands, each msgpack-encoded and base64-wrapped, in a
   ``<script type="application/json" id="rmp-commands">`` list, the last being the
   ``set_animation`` of all tracks (keys as float32 arrays);
3. the caption data (``id="rmp-trial"``) and a small script that replays the commands
   into a ``MeshCat.Viewer``, draws the caption (time, strategy, MII count; red while an
   MII is being flagged) and exposes ``window.rmpScene`` for headless recording:
   ``rmpScene.seek(t_s)`` pauses the animation at trial time ``t_s`` and resolves once
   that frame is drawn; ``rmpScene.capture()`` hides the viewer's control panel.

This is what meshcat's ``Visualizer.static_html()`` produces, without a server: the
commands are lowered here rather than recorded by a running meshcat server. Opening
``file.html#t=12.5`` shows trial time 12.5 s paused. The animation otherwise plays once,
in real time, from the span's start; the viewer's "Animations" panel has play, pause,
reset and a time scrubber.

Size: about 4 bytes per animated number, ×4/3 for base64, that is
``≈ 290 bytes × frames`` plus 0.85 MB of viewer; 300 s at 30 frames/s is about 3.5 MB.
"""

from __future__ import annotations

import base64
import html
import json
import os
from pathlib import Path
from typing import Any

import meshcat
import umsgpack

from rmp_pin.atomic import atomic_path
from rmp_pin.exceptions import InputDataError
from validation.render.scene import Scene

#: The viewer inside the meshcat pip package.
VIEWER_JS = Path(meshcat.__file__).resolve().parent / "viewer" / "dist" / "main.min.js"

_PLAYER_JS = r"""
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
"""

_STYLE = """
body { margin: 0; overflow: hidden; }
#meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
#rmp-caption {
  position: absolute; left: 8px; top: 8px; padding: 4px 8px; white-space: pre;
  font: 14px/1.35 monospace; color: #fff; background: rgba(0, 0, 0, 0.55);
  border-radius: 4px; pointer-events: none;
}
#rmp-caption.mii { background: rgba(200, 20, 20, 0.85); }
"""


def viewer_javascript() -> str:
    """The viewer script of meshcat, read from the installed meshcat package.

    Raises:
        InputDataError: If the package does not ship it.
    """
    try:
        source = VIEWER_JS.read_text(encoding="utf-8")
    except FileNotFoundError as error:
        raise InputDataError(
            str(VIEWER_JS),
            "meshcat's viewer script is missing; "
            "reinstall it: pip install --force-reinstall meshcat",
        ) from error
    # An inline script ends at the first "</script"; the viewer has none, keep it that way.
    return source.replace("</script", "<\\/script")


def encode_command(command: dict[str, Any]) -> str:
    """A lowered meshcat command as base64 of its msgpack bytes."""
    return base64.b64encode(umsgpack.packb(command)).decode("ascii")


def meshcat_html(scene: Scene, *, play: bool = True) -> str:
    """The self-contained HTML document of ``scene``.

    Args:
        scene: The scene.
        play: Whether the animation starts playing when the file is opened.
    """
    commands = [*scene.commands, scene.animation_command(play=play)]
    caption = scene.caption
    trial = {
        "title": caption.title,
        "start_s": scene.span.start_s,
        "fps": scene.span.fps,
        "frame_count": scene.span.frame_count,
        "strategy_names": list(caption.strategy_names),
        "strategy_codes": caption.strategy_codes.tolist(),
        "mii_times_s": list(caption.mii_times_s),
        "fall_times_s": list(caption.fall_times_s),
        "mii_flash_s": caption.mii_flash_s,
    }
    # JSON inside <script>: escape "<" so no "</script>" can end the element early.
    trial_json = json.dumps(trial).replace("<", "\\u003c")
    commands_json = json.dumps([encode_command(c) for c in commands])
    return "".join(
        [
            '<!DOCTYPE html>\n<html>\n<head>\n<meta charset="utf-8">\n',
            f"<title>rmp-pin: {html.escape(caption.title)}</title>\n",
            f"<style>{_STYLE}</style>\n</head>\n<body>\n",
            '<div id="meshcat-pane"></div>\n<div id="rmp-caption"></div>\n',
            f"<script>\n{viewer_javascript()}\n</script>\n",
            f'<script type="application/json" id="rmp-trial">{trial_json}</script>\n',
            f'<script type="application/json" id="rmp-commands">{commands_json}</script>\n',
            f"<script>{_PLAYER_JS}</script>\n</body>\n</html>\n",
        ]
    )


def write_meshcat_html(
    scene: Scene, path: str | os.PathLike[str], *, play: bool = True, owner: str | None = None
) -> Path:
    """Write :func:`meshcat_html` to ``path`` atomically and return the path.

    ``owner``: the output that writes it (:func:`rmp_pin.atomic.atomic_path`); ``None``
    when the user named ``path``.
    """
    target = Path(path)
    with atomic_path(target, owner=owner) as tmp:
        tmp.write_text(meshcat_html(scene, play=play), encoding="utf-8")
    return target
