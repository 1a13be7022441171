"""The input of a machine: a URDF or xacro file, URDF text, a yourdfpy.URDF or a pin.Model.

Each becomes URDF text that the package reads the one way it reads a file: a xacro file
expanded, a ``yourdfpy.URDF`` as its ``write_xml_string()``, a ``pin.Model`` as the URDF of its
joints and frames (:mod:`._pinmodel`). Neither yourdfpy nor Pinocchio is imported here.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..exceptions import MachineFileError, MachineFileNotFound, MachineInputError, XacroError
from ._xacro import expand_xacro, is_xacro, warn_printed

#: How messages name URDF given as text.
TEXT_SOURCE = "URDF text"
#: What ``load_machine`` accepts, for the message of anything else.
ACCEPTED = (
    "a URDF or xacro file (str or os.PathLike), URDF text (a str starting with '<'), "
    "a yourdfpy.URDF or a pin.Model"
)


def _kind(source: object) -> str | None:
    """``"yourdfpy"`` or ``"pinocchio"`` for those objects (by their class; neither imported)."""
    for cls in type(source).__mro__:
        module = cls.__module__.split(".")[0]
        if module == "yourdfpy" and cls.__name__ == "URDF":
            return "yourdfpy"
        if module == "pinocchio" and cls.__name__ == "Model":
            return "pinocchio"
    return None


def _with_mimics(text: str, urdf: object) -> str:
    """The text with the ``<mimic>`` elements yourdfpy 0.0.60 leaves out when it writes."""
    import xml.etree.ElementTree as ET

    mimics = {
        j.name: j.mimic
        for j in getattr(getattr(urdf, "robot", None), "joints", [])
        if getattr(j, "mimic", None) is not None
    }
    if not mimics:
        return text
    root = ET.fromstring(text)
    for element in root.findall("joint"):
        mimic = mimics.get(element.get("name"))
        if mimic is not None and element.find("mimic") is None:
            attributes = {"joint": str(mimic.joint)}
            for key in ("multiplier", "offset"):
                if getattr(mimic, key, None) is not None:
                    attributes[key] = repr(float(getattr(mimic, key)))
            ET.SubElement(element, "mimic", attributes)
    return ET.tostring(root, encoding="unicode")


def _object_text(source: object, kind: str, xacro_args) -> tuple[None, str, str]:
    if kind == "yourdfpy":
        import logging

        name = getattr(getattr(source, "robot", None), "name", "")
        label = f"yourdfpy.URDF {name!r}"
        quiet = logging.getLogger("yourdfpy")  # its filename handler logs unresolved meshes
        level = quiet.level
        quiet.setLevel(logging.ERROR)
        try:
            text = source.write_xml_string()  # type: ignore[attr-defined]
        finally:
            quiet.setLevel(level)
        text = text.decode("utf-8") if isinstance(text, bytes) else text
        text = _with_mimics(text, source)
    else:
        from ._pinmodel import model_label, model_urdf_text

        label = model_label(source)  # type: ignore[arg-type]
        text = model_urdf_text(source)  # type: ignore[arg-type]
    if xacro_args:
        raise XacroError(label, "xacro arguments are given but the input is not a xacro file")
    return None, text, label


def read_text(
    source: str | os.PathLike, xacro_args: Mapping[str, str] | None, package_dirs: Sequence[Path]
) -> tuple[Path | None, str, str]:
    """(path or None, text, label for messages) of a file, URDF text or a xacro file.

    Raises:
        MachineFileNotFound: The file does not exist.
        MachineFileError: It is a folder or cannot be read.
        XacroError: A xacro file that cannot be expanded, or xacro arguments for a non-xacro.
        MachineInputError: Neither a path, URDF text, a yourdfpy.URDF nor a pin.Model.
    """
    kind = _kind(source)
    if kind is not None:
        return _object_text(source, kind, xacro_args)
    if not isinstance(source, (str, os.PathLike)):
        raise MachineInputError(
            f"load_machine() got {type(source).__module__}.{type(source).__qualname__}; "
            f"it accepts {ACCEPTED}"
        )
    if isinstance(source, str) and source.lstrip().startswith("<"):
        if xacro_args:
            raise XacroError(TEXT_SOURCE, "xacro arguments are given but the input is URDF text")
        return None, source, TEXT_SOURCE
    path = Path(source)
    if not path.exists():
        raise MachineFileNotFound(str(path))
    if path.is_dir():
        raise MachineFileError(str(path), "is a directory; give the path of a URDF file")
    if is_xacro(path):
        text, printed = expand_xacro(path, xacro_args, package_dirs)
        warn_printed(path, printed)
        return path, text, str(path)
    if xacro_args:
        raise XacroError(
            str(path),
            "xacro arguments (--xacro-arg) are given but the file is not xacro (its name does "
            "not end in .xacro)",
        )
    try:
        return path, path.read_text(encoding="utf-8"), str(path)
    except (OSError, UnicodeDecodeError) as exc:
        raise MachineFileError(str(path), f"cannot be read: {exc}") from None
