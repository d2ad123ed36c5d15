#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz harnesses into tests/fuzz/corpus/<harness>/.

Every seed is tiny (a few hundred bytes at most), valid or nearly valid, so the fuzzer
starts next to the interesting paths.  Standard library only (PNG by hand with zlib).
Run from anywhere: python3 tests/fuzz/make_corpus.py
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def put(harness, name, data):
    d = os.path.join(HERE, "corpus", harness)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def png(width, height, bit_depth, colour_type, rows):
    """rows: list of bytes objects, one per row, already in PNG sample layout."""
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + r for r in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def rgb(w, h):
    return png(w, h, 8, 2, [bytes((17 * x + 5 * y) % 256 for x in range(w) for _ in range(3)) for y in range(h)])


def grey8(w, h):
    return png(w, h, 8, 0, [bytes((40 * x + y) % 256 for x in range(w)) for y in range(h)])


def depth16(w, h, zero_every=3):
    return png(w, h, 16, 0, [b"".join(struct.pack(">H", 0 if (x + y) % zero_every == 0 else 1000 + 10 * x + y)
                                      for x in range(w)) for y in range(h)])


SEP = b"\n--kintraj-depth--\n"


def frame_pair():
    put("frame_pair", "rgb_4x3", rgb(4, 3) + SEP + depth16(4, 3))
    put("frame_pair", "grey_4x3", grey8(4, 3) + SEP + depth16(4, 3))
    put("frame_pair", "one_pixel", rgb(1, 1) + SEP + depth16(1, 1, zero_every=2))
    put("frame_pair", "thin_2x9", rgb(2, 9) + SEP + depth16(2, 9))
    put("frame_pair", "depth_8bit", rgb(4, 3) + SEP + grey8(4, 3))
    put("frame_pair", "size_mismatch", rgb(4, 3) + SEP + depth16(3, 4))
    put("frame_pair", "truncated_depth", rgb(4, 3) + SEP + depth16(4, 3)[:40])
    put("frame_pair", "all_depth_missing", rgb(3, 2) + SEP + depth16(3, 2, zero_every=1))


def pfm():
    px = [1.5, -2.0, 0.25, float("nan"), 0.0, 3.0, -1e-3, 7.0, 8.0, 1e30, -0.0, 2.5]
    put("pfm", "le_2x2", b"PF\n2 2\n-1\n" + struct.pack("<12f", *px))
    put("pfm", "be_2x2", b"PF\n2 2\n1.0\n" + struct.pack(">12f", *px))
    put("pfm", "one_pixel", b"PF\n1 1\n-1\n" + struct.pack("<3f", 0.1, 0.2, 0.3))
    put("pfm", "grey_pf", b"Pf\n1 1\n-1\n" + struct.pack("<f", 1.0))
    put("pfm", "truncated", b"PF\n3 2\n-1\n" + struct.pack("<5f", *px[:5]))
    put("pfm", "huge_header", b"PF\n100000 100000\n-1\n" + struct.pack("<3f", 0, 0, 0))


def flo():
    magic = struct.pack("<f", 202021.25)
    put("flo", "valid_2x2", magic + struct.pack("<ii", 2, 2) + struct.pack("<8f", 1, 2, -3, 4, 0.5, 1e10, 0, 0))
    put("flo", "one_pixel", magic + struct.pack("<ii", 1, 1) + struct.pack("<2f", float("nan"), 1))
    put("flo", "truncated", magic + struct.pack("<ii", 4, 4) + struct.pack("<3f", 1, 2, 3))
    put("flo", "negative_size", magic + struct.pack("<ii", -2, 2))
    put("flo", "huge_header", magic + struct.pack("<ii", 0x7FFFFFFF, 0x7FFFFFFF) + struct.pack("<2f", 1, 2))


def camera():
    put("camera", "valid.yaml", "%YAML:1.0\n---\nfx: 525.\nfy: 525.\ncx: 319.5\ncy: 239.5\ndepth_scale: 1000.\n")
    put("camera", "ints.yaml", "%YAML:1.0\nfx: 500\nfy: 501\ncx: 320\ncy: 240\ndepth_scale: 5000\n")
    put("camera", "missing_key.yaml", "%YAML:1.0\nfx: 525.\nfy: 525.\ncx: 319.5\n")
    put("camera", "negative_fx.yaml", "%YAML:1.0\nfx: -1.\nfy: 525.\ncx: 1.\ncy: 1.\ndepth_scale: 1000.\n")
    put("camera", "string_value.yaml", "%YAML:1.0\nfx: abc\nfy: 525.\ncx: 1.\ncy: 1.\ndepth_scale: 1000.\n")
    put("camera", "valid.json", '{"fx": 525.0, "fy": 525.0, "cx": 319.5, "cy": 239.5, "depth_scale": 1000.0}\n')
    put("camera", "valid.xml", '<?xml version="1.0"?>\n<opencv_storage>\n<fx>525.</fx><fy>525.</fy><cx>3.</cx>'
                               '<cy>2.</cy><depth_scale>1000.</depth_scale>\n</opencv_storage>\n')
    put("camera", "nested.yaml", "%YAML:1.0\nfx: [1, 2]\nfy: {a: 1}\ncx: 1.\ncy: 1.\ndepth_scale: 1.\n")


def trajectory_csv():
    h = "track_id,frame,x,y,z,u,v\n"
    put("trajectory_csv", "with_pixels", h + "1,0,0.1,0.2,1.5,10,20\n1,1,0.11,0.21,1.49,10.5,20.5\n2,5,-1,0,2,,\n")
    put("trajectory_csv", "unordered_rows", h + "7,3,0,0,1,,\n7,2,0,0,1,,\n7,4,1e-3,2e-3,3,,\n")
    put("trajectory_csv", "crlf", h.replace("\n", "\r\n") + "1,0,0,0,1,1,1\r\n")
    put("trajectory_csv", "gap", h + "1,0,0,0,1,,\n1,2,0,0,1,,\n")
    put("trajectory_csv", "repeat", h + "1,0,0,0,1,,\n1,0,0,0,1,,\n")
    put("trajectory_csv", "bad_number", h + "1,0,nan,0,1,,\n")
    put("trajectory_csv", "header_only", h)
    put("trajectory_csv", "big_values", h + "-9223372036854775808,100000000,1e300,-1e300,1e-300,3e38,-3e38\n")


def manifest():
    put("manifest", "sequences", "sequence,subject,gesture\nseq_a,p01,wave\nseq_b,p02,wave\n")
    put("manifest", "tracks", "tracks,subject,gesture\nt1.csv,p01,G1\r\nt2.csv,p02,G2\n\n")
    put("manifest", "unknown_column", "sequence,subject,gesture,extra\nseq_a,p01,wave,1\n")
    put("manifest", "missing_source", "sequence,subject,gesture\nnope,p01,wave\n")
    put("manifest", "empty_field", "tracks,subject,gesture\nt1.csv,,G1\n")
    put("manifest", "header_only", "tracks,subject,gesture\n")


def sequence():
    tum_sep = "\n--depth.txt--\n"
    put("sequence", "tum_two", "\x00# colour\n1.000 rgb/1.png\n1.033 rgb/2.png" + tum_sep +
        "# depth\n1.001 depth/1.png\n1.034 depth/2.png\n")
    put("sequence", "tum_one_frame", "\x00" + "5 rgb/1.png" + tum_sep + "5.01 depth/1.png\n")
    put("sequence", "tum_sizes_differ", "\x00" + "1 rgb/1.png\n2 rgb/big.png" + tum_sep + "1 depth/1.png\n2 depth/2.png\n")
    put("sequence", "tum_8bit_depth", "\x00" + "1 rgb/1.png" + tum_sep + "1 depth/d8.png\n")
    put("sequence", "tum_no_match", "\x00" + "1 rgb/1.png" + tum_sep + "9 depth/1.png\n")
    put("sequence", "tum_missing_file", "\x00" + "1 rgb/none.png" + tum_sep + "1 depth/1.png\n")
    put("sequence", "folders_two", "\x01c 1.png\nd 1.png\nc 2.png\nd 2.png\n")
    put("sequence", "folders_natural", "\x01c 10.png\nd 10.png\nc 9.png\nd 9.png\nc 009.png\nd 009.png\n")
    put("sequence", "folders_unpaired", "\x01c 1.png\nd 2.png\n")
    put("sequence", "folders_empty", "\x01")


def msrc12_row(t, value="1", tracked=True):
    joints = " ".join([value] * 80) if tracked else " ".join(["0"] * 80)
    return f"{t} {joints}\n"


def msrc12():
    put("msrc12_csv", "two_rows", msrc12_row(0) + msrc12_row(33333, "0.5"))
    put("msrc12_csv", "untracked_row", msrc12_row(0, tracked=False) + msrc12_row(33333) + msrc12_row(66666))
    put("msrc12_csv", "commas", msrc12_row(10).replace(" ", ","))
    put("msrc12_csv", "short_row", "0 1 1 1\n")
    put("msrc12_csv", "negative_time", msrc12_row(-9223372036854775808) + msrc12_row(9223372036854775807))
    put("msrc12_tagstream", "two", "XQPCTick;Tag\n1662483;G5 Wind it up\n3324966;G12 Kick\n")
    put("msrc12_tagstream", "header_only", "XQPCTick;Tag\r\n")
    put("msrc12_tagstream", "bad_tag", "XQPCTick;Tag\n5;Wave\n")
    put("msrc12_tagstream", "big_tick", "XQPCTick;Tag\n9223372036854775807;G1 x\n")
    sep = "\n--tagstream--\n"
    csv = msrc12_row(0) + msrc12_row(33333) + msrc12_row(66666)
    put("msrc12_convert", "one_instance", csv + sep + "XQPCTick;Tag\n1662483;G5 Wind it up\n")
    put("msrc12_convert", "wrong_gesture", csv + sep + "XQPCTick;Tag\n1662483;G2 Duck\n")
    put("msrc12_convert", "outside", csv + sep + "XQPCTick;Tag\n99999999999;G5 x\n")
    put("msrc12_convert", "extreme_times", msrc12_row(-9223372036854775807) + msrc12_row(0) + sep +
        "XQPCTick;Tag\n0;G5 x\n")


def fnv1a(data):
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def descriptor_cache():
    payload = struct.pack("<IQQ", 2, 2, 2) + struct.pack("<4d", 1, -2, 0.5, 3) + struct.pack("<QQ", 0, 3)
    entry = b"KTDC" + struct.pack("<IQQ", 1, len(payload), fnv1a(payload)) + payload
    put("descriptor_cache", "valid", entry)
    put("descriptor_cache", "truncated", entry[:-5])
    put("descriptor_cache", "bad_checksum", entry[:-1] + b"\x01")
    huge = struct.pack("<IQQ", 1, 0xFFFFFFFFFFFFFFFF, 0xFFFFFFFFFFFFFFFF)
    put("descriptor_cache", "huge_matrix", b"KTDC" + struct.pack("<IQQ", 1, len(huge), fnv1a(huge)) + huge)
    put("descriptor_cache", "huge_header", b"KTDC" + struct.pack("<IQQ", 1, 1 << 40, 0))


if __name__ == "__main__":
    frame_pair()
    pfm()
    flo()
    camera()
    trajectory_csv()
    manifest()
    sequence()
    msrc12()
    descriptor_cache()
