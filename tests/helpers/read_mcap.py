#!/usr/bin/env python3
"""Independent reader of frostrock run logs, built on the PyPI `mcap` package.

Prints one JSON object on stdout:

    {
      "mode": "indexed" | "linear",
      "has_summary": bool,            # indexed mode: summary section found
      "library": str,                 # header's library field
      "channels": [{"id", "topic", "schema", "schema_encoding",
                    "message_encoding", "messages"}],   # messages counted by iterating
      "statistics": {"message_count", "channel_message_counts": {topic: n}} | null,
      "metadata": [{"name", "metadata": {key: value}}],
      "attachments": [{"name", "media_type", "size"}],
      "messages": [{"log_time", "sequence", "data"}],   # only with --topic
      "truncated": bool               # linear mode: the file ended mid-record
    }

Default (indexed) mode is what independent readers do: it reads the summary
at the end of the file and fails (exit 1) when there is none, which is how a
log cut short by a killed run looks until `frostrock recover` rewrites it.
`--linear` reads the data section from the start instead (no summary needed)
and, on a file cut short, reports what precedes the cut with "truncated": true.

Usage: read_mcap.py FILE [--topic TOPIC] [--linear] [--validate TOPIC]...

`--validate TOPIC` (repeatable) checks every message of TOPIC against its
channel's JSON Schema (types, properties, required keys, array items; the
subset our schemas use) and adds "validated": {topic: {"schema": name,
"messages": n, "errors": [first errors]}} to the output.
Needs: pip install mcap   (zstd chunks need the `zstandard` package it pulls in)
"""

import argparse
import json
import sys


def tolerant(items, linear, out):
    """Yields from `items`; in linear mode a read error ends the stream and
    marks the output truncated (indexed mode lets it propagate)."""
    try:
        yield from items
    except Exception as e:  # noqa: BLE001 - the reader's errors have no common base
        if not linear:
            raise
        out["truncated"] = True
        out.setdefault("truncation_errors", []).append(f"{type(e).__name__}: {e}")


def summarise(path, topic=None, linear=False):
    from mcap.reader import NonSeekingReader, make_reader

    with open(path, "rb") as f:
        reader = NonSeekingReader(f, validate_crcs=True) if linear else make_reader(
            f, validate_crcs=True
        )
        out = {"mode": "linear" if linear else "indexed", "truncated": False}
        if linear:
            out["has_summary"] = False
            out["statistics"] = None
        else:
            out["library"] = reader.get_header().library
            summary = reader.get_summary()
            if summary is None:
                raise RuntimeError("no summary section (file not finished)")
            out["has_summary"] = True
            stats = summary.statistics
            if stats is None:
                out["statistics"] = None
            else:
                out["statistics"] = {
                    "message_count": stats.message_count,
                    "channel_message_counts": {
                        summary.channels[cid].topic: n
                        for cid, n in sorted(stats.channel_message_counts.items())
                    },
                }
        channels = {}
        messages = []
        for schema, channel, message in tolerant(
            reader.iter_messages(log_time_order=False), linear, out
        ):
            entry = channels.setdefault(
                channel.id,
                {
                    "id": channel.id,
                    "topic": channel.topic,
                    "schema": schema.name if schema is not None else "",
                    "schema_encoding": schema.encoding if schema is not None else "",
                    "message_encoding": channel.message_encoding,
                    "messages": 0,
                },
            )
            entry["messages"] += 1
            if topic is not None and channel.topic == topic:
                messages.append(
                    {
                        "log_time": message.log_time,
                        "sequence": message.sequence,
                        "data": json.loads(message.data),
                    }
                )
        if not linear:
            # Channels registered without messages still belong in the listing.
            for cid, channel in summary.channels.items():
                if cid not in channels:
                    schema = summary.schemas.get(channel.schema_id)
                    channels[cid] = {
                        "id": cid,
                        "topic": channel.topic,
                        "schema": schema.name if schema is not None else "",
                        "schema_encoding": schema.encoding if schema is not None else "",
                        "message_encoding": channel.message_encoding,
                        "messages": 0,
                    }
        out["channels"] = [channels[k] for k in sorted(channels)]
        if linear:
            # A NonSeekingReader is single-pass: reopen for the other records.
            f.seek(0)
            reader = NonSeekingReader(f)
        out["metadata"] = [
            {"name": m.name, "metadata": dict(m.metadata)}
            for m in tolerant(reader.iter_metadata(), linear, out)
        ]
        if linear:
            f.seek(0)
            reader = NonSeekingReader(f)
        out["attachments"] = [
            {"name": a.name, "media_type": a.media_type, "size": len(a.data)}
            for a in tolerant(reader.iter_attachments(), linear, out)
        ]
        if topic is not None:
            messages.sort(key=lambda m: (m["log_time"], m["sequence"]))
            out["messages"] = messages
        return out


def schema_errors(value, schema, path="$"):
    """Errors of `value` against `schema` (type, properties, required, items)."""
    kinds = {
        "object": dict,
        "array": list,
        "string": str,
        "boolean": bool,
        "integer": int,
        "number": (int, float),
    }
    errors = []
    t = schema.get("type")
    if t is not None:
        ok = isinstance(value, kinds[t]) and not (t in ("integer", "number") and isinstance(value, bool))
        if not ok:
            return [f"{path}: {type(value).__name__} is not {t}"]
    if isinstance(value, dict):
        for key in schema.get("required", []):
            if key not in value:
                errors.append(f"{path}: missing {key}")
        props = schema.get("properties", {})
        for key, v in value.items():
            if key in props:
                errors.extend(schema_errors(v, props[key], f"{path}.{key}"))
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value):
            errors.extend(schema_errors(v, schema["items"], f"{path}[{i}]"))
    return errors


def validate(path, topics):
    """{topic: {"schema", "messages", "errors"}} for each topic in `topics`."""
    from mcap.reader import make_reader

    out = {t: {"schema": "", "messages": 0, "errors": []} for t in topics}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(topics=list(topics)):
            entry = out[channel.topic]
            entry["schema"] = schema.name
            entry["messages"] += 1
            errs = schema_errors(json.loads(message.data), json.loads(schema.data))
            entry["errors"].extend(errs[: max(0, 10 - len(entry["errors"]))])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file")
    parser.add_argument("--topic", help="also print the decoded messages of this topic")
    parser.add_argument(
        "--linear", action="store_true", help="read the data section, not the summary"
    )
    parser.add_argument(
        "--validate",
        action="append",
        default=[],
        help="check every message of this topic against its JSON Schema",
    )
    args = parser.parse_args()
    try:
        import mcap  # noqa: F401
    except ImportError:
        print(json.dumps({"error": "python package `mcap` is not installed"}), file=sys.stderr)
        return 3
    try:
        out = summarise(args.file, args.topic, args.linear)
        if args.validate:
            out["validated"] = validate(args.file, args.validate)
    except Exception as e:  # noqa: BLE001 - any reader failure is reported, not raised
        print(json.dumps({"error": f"{type(e).__name__}: {e}"}), file=sys.stderr)
        return 1
    json.dump(out, sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
