"""Text in the 3D scene: a label drawn as a texture on a thin plate.

meshcat 0.3.2 has no text primitive. The page carries the full legend; this label puts the
screw's figures next to its axis inside the scene itself, so that they are there in any
meshcat viewer (``show(..., vis=your_visualizer)``) and in captured images.
"""

from __future__ import annotations

import io

import numpy as np

#: Pixels per text line of the texture.
LINE_PX = 34


def _font(size: int):
    """DejaVu Sans (matplotlib ships it; it has µ and ″), else Pillow's default font."""
    import importlib.util
    from pathlib import Path

    from PIL import ImageFont

    spec = importlib.util.find_spec("matplotlib")
    if spec is not None and spec.origin:
        path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf"
        if path.is_file():
            return ImageFont.truetype(str(path), size), True
    return ImageFont.load_default(size=size), False


def text_png(lines: list[str], rgb: tuple[float, float, float]) -> tuple[bytes, int, int]:
    """A PNG of the lines (dark text on a light box) and its size in pixels."""
    from PIL import Image, ImageDraw

    font, full = _font(int(LINE_PX * 0.72))
    if not full:  # Pillow's own font lacks µ and ″
        lines = [ln.replace("µ", "u").replace("″", " arcsec") for ln in lines]
    pad = LINE_PX // 2
    width = int(max(font.getbbox(line)[2] for line in lines)) + 2 * pad
    height = LINE_PX * len(lines) + pad
    image = Image.new("RGBA", (width, height), (255, 255, 255, 255))
    draw = ImageDraw.Draw(image)
    colour = tuple(int(255 * c) for c in rgb)
    draw.rectangle([0, 0, width - 1, height - 1], outline=(*colour, 255), width=3)
    for i, line in enumerate(lines):
        draw.text(
            (pad, pad // 2 + i * LINE_PX),
            line,
            font=font,
            fill=(30, 30, 30, 255) if i else (*colour, 255),
        )
    out = io.BytesIO()
    image.save(out, format="PNG")
    return out.getvalue(), width, height


def draw_label(
    vis,
    lines: list[str],
    position: np.ndarray,
    facing: np.ndarray,
    height: float,
    rgb: tuple[float, float, float],
) -> np.ndarray:
    """Draw a text plate centred at ``position`` (m), its face towards ``facing``.

    Args:
        vis: The meshcat node of the label.
        lines: The text, first line as a title in ``rgb``.
        position: The plate's centre in the parent frame (m), shape (3,).
        facing: Direction from the plate towards the viewer, shape (3,).
        height: The plate's height (m); its width follows the text.
        rgb: The title's and the border's colour.

    Returns:
        The plate's placement (4 x 4): x along the text, y up the text, z its normal.
    """
    import meshcat.geometry as g

    data, width_px, height_px = text_png(lines, rgb)
    width = height * width_px / height_px
    normal = np.asarray(facing, float) / np.linalg.norm(facing)
    up = np.array([0.0, 0.0, 1.0]) - normal[2] * normal
    if np.linalg.norm(up) < 1e-6:
        up = np.array([0.0, 1.0, 0.0]) - normal[1] * normal
    up /= np.linalg.norm(up)
    across = np.cross(up, normal)
    placement = np.eye(4)
    placement[:3, 0], placement[:3, 1], placement[:3, 2] = across, up, normal
    placement[:3, 3] = position
    texture = g.ImageTexture(image=g.PngImage(data))
    # Drawn over everything, so that no part of the machine cuts the text.
    material = g.MeshBasicMaterial(
        map=texture, transparent=True, opacity=1.0, depthTest=False, depthWrite=False
    )
    # A thin box (meshcat 0.3.2 has no plane): its +z face shows the texture upright.
    vis.set_object(g.Box([width, height, height / 200]), material)
    vis.set_transform(placement)
    vis.set_property("renderOrder", 10)  # after the x-ray screw, so nothing crosses the text
    return placement
