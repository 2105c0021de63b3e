"""Write crates/record/tests/fixtures/python-zstd.mcap with the reference MCAP writer (the
`mcap` package, its default zstd chunk compression): 100 messages `message <k>` on one channel,
in chunks of about 256 bytes, with a metadata record. Gauntlet's reader must deliver every one.

    tools/.venv/bin/python tools/gen_zstd_fixture.py
"""

from pathlib import Path

from mcap.writer import CompressionType, Writer

out = Path(__file__).resolve().parent.parent / "crates/record/tests/fixtures/python-zstd.mcap"
out.parent.mkdir(parents=True, exist_ok=True)
with out.open("wb") as f:
    w = Writer(f, chunk_size=256, compression=CompressionType.ZSTD)
    w.start(profile="", library="python mcap reference writer")
    schema = w.register_schema(name="text", encoding="", data=b"")
    channel = w.register_channel(topic="/text", message_encoding="text", schema_id=schema)
    w.add_metadata("written_by", {"tool": "tools/gen_zstd_fixture.py"})
    for k in range(100):
        w.add_message(channel, log_time=k * 1_000_000, data=f"message {k}".encode(),
                      publish_time=k * 1_000_000, sequence=k)
    w.finish()
print(f"wrote {out} ({out.stat().st_size} bytes)")
