# SPDX-License-Identifier: MIT
"""The check the recorder writes into each of its MCAP metadata records, and the readers verify.

MCAP gives chunks and attachments a CRC of their own, but not metadata records or the header,
and the data section's CRC (DataEnd) only says that some byte of the data section changed, not
which. So every metadata record the recorder writes carries one more key, ``crc32``: the CRC-32
of the file header's profile and library and of the record's name and other key/values. A
reader can then tell a damaged metadata record (or header) from one that is intact, record by
record. No rclpy here: the reader imports it without ROS.
"""
from __future__ import annotations

import json
import zlib

CRC_KEY = "crc32"


def metadata_crc(profile: str, library: str, name: str, values: dict[str, str]) -> str:
    """8 hex digits: CRC-32 of the canonical JSON of [profile, library, name, the sorted
    (key, value) pairs of ``values`` except ``crc32``]."""
    pairs = sorted((k, v) for k, v in values.items() if k != CRC_KEY)
    text = json.dumps([profile, library, name, pairs], ensure_ascii=False)
    return f"{zlib.crc32(text.encode('utf-8')):08x}"
