"""The FIRASim messages, built at import from the ``.proto`` files beside this module.

The files are the protocol's one source (``proto/common.proto``, ``proto/packet.proto``):
a small reader of their proto3 subset (messages of scalar, message and repeated fields)
turns them into descriptors in a private pool, and protobuf's message factory makes the
classes. No ``protoc`` step, and no generated code to fall out of step with the installed
protobuf runtime.
"""

from __future__ import annotations

import re
from importlib import resources
from typing import Any

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

FILES = ("common.proto", "packet.proto")
_SCALARS = {
    "double": descriptor_pb2.FieldDescriptorProto.TYPE_DOUBLE,
    "float": descriptor_pb2.FieldDescriptorProto.TYPE_FLOAT,
    "uint32": descriptor_pb2.FieldDescriptorProto.TYPE_UINT32,
    "int32": descriptor_pb2.FieldDescriptorProto.TYPE_INT32,
    "bool": descriptor_pb2.FieldDescriptorProto.TYPE_BOOL,
    "string": descriptor_pb2.FieldDescriptorProto.TYPE_STRING,
}
_FIELD = re.compile(r"^(repeated\s+)?([\w.]+)\s+(\w+)\s*=\s*(\d+)\s*;$")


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


def _build() -> dict[str, Any]:
    pool = descriptor_pool.DescriptorPool()
    parsed = {}
    for name in FILES:
        text = resources.files("pfnav.vss").joinpath("proto").joinpath(name).read_text("utf-8")
        parsed[name] = parse(text)
    where = {msg: pkg for pkg, _, messages in parsed.values() for msg in messages}
    classes = {}
    for name in FILES:
        package, imports, messages = parsed[name]
        proto = descriptor_pb2.FileDescriptorProto(name=name, package=package, syntax="proto3")
        proto.dependency.extend(imports)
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
                    fp.type = descriptor_pb2.FieldDescriptorProto.TYPE_MESSAGE
                    fp.type_name = "." + full
        pool.Add(proto)
        for msg in messages:
            classes[msg] = message_factory.GetMessageClass(
                pool.FindMessageTypeByName(f"{package}.{msg}"))
    return classes


_CLASSES = _build()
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
