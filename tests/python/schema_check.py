"""The subset of JSON Schema that docs/schema/*.json use (tests/support/json_schema_check.h is
the same checker in C++): type, required, properties, patternProperties, additionalProperties,
items, minItems, maxItems, enum, const and local $ref. problems() lists what does not conform."""
import json
import pathlib
import re

SCHEMA_DIR = pathlib.Path(__file__).resolve().parents[2] / "docs" / "schema"

TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
}


def load(location):
    """'solve.json' or 'records.json#/$defs/MaskResult' -> (schema, root)."""
    name, _, pointer = location.partition("#")
    root = json.loads((SCHEMA_DIR / name).read_text())
    schema = root
    for part in filter(None, pointer.split("/")):
        schema = schema[part]
    return schema, root


def problems(schema, value, root=None, path="$"):
    root = schema if root is None else root
    out = []
    if "$ref" in schema:
        return problems(root["$defs"][schema["$ref"].split("/")[-1]], value, root, path)
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(TYPES[t](value) for t in types):
            return [f"{path}: expected type {types}, got {str(value)[:80]}"]
    if "const" in schema and value != schema["const"]:
        out.append(f"{path}: expected {schema['const']!r}, got {value!r}")
    if "enum" in schema and value not in schema["enum"]:
        out.append(f"{path}: {value!r} not in {schema['enum']}")
    if isinstance(value, dict):
        out += [f"{path}: missing required key {k!r}" for k in schema.get("required", []) if k not in value]
        properties, patterns = schema.get("properties", {}), schema.get("patternProperties", {})
        for key, v in value.items():
            known = key in properties
            if known:
                out += problems(properties[key], v, root, f"{path}.{key}")
            for pattern, sub in patterns.items():
                if re.search(pattern, key):
                    known = True
                    out += problems(sub, v, root, f"{path}.{key}")
            extra = schema.get("additionalProperties", True)
            if not known and extra is False:
                out.append(f'{path}: key "{key}" is not in the schema')
            elif not known and isinstance(extra, dict):
                out += problems(extra, v, root, f"{path}.{key}")
    if isinstance(value, list):
        if len(value) < schema.get("minItems", 0):
            out.append(f"{path}: fewer than {schema['minItems']} items")
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            out.append(f"{path}: more than {schema['maxItems']} items")
        if "items" in schema:
            for i, v in enumerate(value):
                out += problems(schema["items"], v, root, f"{path}[{i}]")
    return out
