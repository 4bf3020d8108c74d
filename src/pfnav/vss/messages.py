"""The FIRASim and VSSRef messages, built at import from the ``.proto`` files beside this
module.

The files are the protocols' one source (``proto/common.proto``, ``proto/packet.proto``;
the league referee's ``proto/vssref_*.proto``): a small reader of their proto3 subset
(enums, and messages of scalar, enum, message and repeated fields) turns them into
descriptors in a private pool for each protocol (both name a ``Robot`` and a ``Frame``),
and protobuf's message factory makes the classes. No ``protoc`` step, and no generated
code to fall out of step with the installed protobuf runtime.
"""

from __future__ import annotations

import re
from importlib import resources
from typing import Any

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

FILES = ("common.proto", "packet.proto")
VSSREF_FILES = ("vssref_common.proto", "vssref_command.proto", "vssref_placement.proto")
_SCALARS = {
    "double": descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
    "float": descriptor_pb2.FieldDescriptorProto.TYPE_FLOAT,
    "uint32": descriptor_pb2.FieldDescriptorProto.TYPE_UINT32,
    "int32": descriptor_pb2.FieldDescriptorProto.TYPE_INT32,
    "bool": descriptor_pb2.FieldDescriptorProto.TYPE_BOOL,
    "string": descriptor_pb2.FieldDescriptorProto.TYPE_STRING,
}
_FIELD = re.compile(r"^(repeated\s+)?([\w.]+)\s+(\w+)\s*=\s*(\d+)\s*;$")
_VALUE = re.compile(r"^(\w+)\s*=\s*(\d+)$")


def enums(text: str) -> dict[str, list[tuple[str, int]]]:
    """A proto3 file's top-level enums: name → [(value, number)]."""
    text = re.sub(r"//[^\n]*", "", text)
    found: dict[str, list[tuple[str, int]]] = {}
    for name, body in re.findall(r"\benum\s+(\w+)\s*\{([^{}]*)\}", text):
        values = []
        for line in body.split(";"):
            line = line.strip()
            if not line:
                continue
            m = _VALUE.match(line)
            if m is None:
                raise ValueError(f"enum {name}: cannot read the value '{line}'")
            values.append((m.group(1), int(m.group(2))))
        found[name] = values
    return found


def parse(text: str) -> tuple[str, list[str], dict[str, list[tuple[bool, str, str, int]]]]:
    """A proto3 file's package, imports and messages: name → [(repeated, type, field,
    number)]."""
    text = re.sub(r"//[^\n]*", "", text)
    package = re.search(r"\bpackage\s+([\w.]+)\s*;", text)
    imports = re.findall(r'\bimport\s+"([^"]+)"\s*;', text)
    messages: dict[str, list[tuple[bool, str, str, int]]] = {}
    for name, body in re.findall(r"\bmessage\s+(\w+)\s*\{([^{}]*)\}", text):
        fields = []
        for line in body.split(";"):
            line = line.strip()
            if not line:
                continue
            m = _FIELD.match(line + ";")
            if m is None:
                raise ValueError(f"message {name}: cannot read the field '{line}'")
            fields.append((bool(m.group(1)), m.group(2), m.group(3), int(m.group(4))))
        messages[name] = fields
    return (package.group(1) if package else ""), imports, messages


def _build(files: tuple[str, ...]) -> dict[str, Any]:
    """The message classes of the package's ``proto/`` files (``build``)."""
    folder = resources.files("pfnav.vss").joinpath("proto")
    return build({name: folder.joinpath(name).read_text("utf-8") for name in files})


def build(texts: dict[str, str]) -> dict[str, Any]:
    """Message classes (and enums, as name → number) by simple name, from .proto texts by
    file name (in dependency order), in a descriptor pool of their own: two protocols that
    both name a ``Robot`` do not clash."""
    pool = descriptor_pool.DescriptorPool()
    parsed, enumed = {}, {}
    files = tuple(texts)
    for name, text in texts.items():
        parsed[name], enumed[name] = parse(text), enums(text)
    where = {msg: pkg for pkg, _, messages in parsed.values() for msg in messages}
    kinds = {e: parsed[name][0] for name in files for e in enumed[name]}
    where.update(kinds)
    classes: dict[str, Any] = {}
    for name in files:
        package, imports, messages = parsed[name]
        proto = descriptor_pb2.FileDescriptorProto(name=name, package=package, syntax="proto3")
        proto.dependency.extend(imports)
        for enum, values in enumed[name].items():
            ep = proto.enum_type.add(name=enum)
            for value, number in values:
                ep.value.add(name=value, number=number)
        for msg, fields in messages.items():
            mp = proto.message_type.add(name=msg)
            for repeated, kind, field, number in fields:
                fp = mp.field.add(name=field, number=number, json_name=field)
                fp.label = (descriptor_pb2.FieldDescriptorProto.LABEL_REPEATED if repeated
                            else descriptor_pb2.FieldDescriptorProto.LABEL_OPTIONAL)
                if kind in _SCALARS:
                    fp.type = _SCALARS[kind]
                else:
                    simple = kind.rsplit(".", 1)[-1]
                    full = kind if "." in kind else f"{where.get(simple, package)}.{simple}"
                    fp.type = (descriptor_pb2.FieldDescriptorProto.TYPE_ENUM if simple in kinds
                               else descriptor_pb2.FieldDescriptorProto.TYPE_MESSAGE)
                    fp.type_name = "." + full
        pool.Add(proto)
        for msg in messages:
            classes[msg] = message_factory.GetMessageClass(
                pool.FindMessageTypeByName(f"{package}.{msg}"))
        for enum in enumed[name]:
            classes[enum] = {v.name: v.number
                             for v in pool.FindEnumTypeByName(f"{package}.{enum}").values}
    return classes


_CLASSES = _build(FILES)
Ball: Any = _CLASSES["Ball"]
Robot: Any = _CLASSES["Robot"]
Field: Any = _CLASSES["Field"]
Frame: Any = _CLASSES["Frame"]
Environment: Any = _CLASSES["Environment"]
Command: Any = _CLASSES["Command"]
Commands: Any = _CLASSES["Commands"]
RobotReplacement: Any = _CLASSES["RobotReplacement"]
BallReplacement: Any = _CLASSES["BallReplacement"]
Replacement: Any = _CLASSES["Replacement"]
Packet: Any = _CLASSES["Packet"]

_VSSREF = _build(VSSREF_FILES)
#: The league referee's messages (package ``VSSRef``), and its enums as name → number.
RefRobot: Any = _VSSREF["Robot"]
RefFrame: Any = _VSSREF["Frame"]
RefCommand: Any = _VSSREF["VSSRef_Command"]
RefPlacement: Any = _VSSREF["VSSRef_Placement"]
FOUL: dict[str, int] = _VSSREF["Foul"]
COLOR: dict[str, int] = _VSSREF["Color"]
QUADRANT: dict[str, int] = _VSSREF["Quadrant"]
HALF: dict[str, int] = _VSSREF["Half"]
