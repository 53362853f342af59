#!/usr/bin/python3
"""Reads a Footfall motion tensor with OpenImageIO, independently of Footfall's reader.

Usage: /usr/bin/python3 read_tensor_oiio.py TENSOR.exr [NAME]
NAME picks tensor NAME of a multi-part clip file (parts "NAME/joints", "NAME/frames");
without it the single-tensor parts "joints" and "frames" are read. Both layouts: the
joints part is x = frame, y = joint when footfall:layout is "time-rows", else (frame-rows,
and version-1 files without the attribute) x = joint, y = frame.
Prints, one line each:
  joints <name> <name> ...                  (footfall:jointNames)
  parents <p> <p> ...                       (footfall:parents)
  layout <time-rows | frame-rows>
  size <frames> <joints>
  pos <frame> <joint> <x> <y> <z>           (part "joints", channels pos.x pos.y pos.z)
  frame <frame> <name>=<value> ...          (part "frames", every channel)
Exits 77 when OpenImageIO is not importable (the C++ test then skips), 1 on a bad file.
"""
import sys

try:
    import OpenImageIO as oiio
except ImportError:
    sys.exit(77)


def read_part(path, name):
    """The subimage (EXR part) called name, as an ImageBuf. ImageBuf.getpixel needs no numpy."""
    first = oiio.ImageBuf(path, 0, 0)
    if first.has_error:
        raise SystemExit(first.geterror())
    for index in range(first.nsubimages):
        buf = oiio.ImageBuf(path, index, 0)
        if buf.spec().getattribute("oiio:subimagename") == name:
            return buf.spec(), buf
    raise SystemExit(f"no part named {name!r}")


def main(path, name=""):
    prefix = name + "/" if name else ""
    spec, pixels = read_part(path, prefix + "joints")
    names = spec.getattribute("footfall:jointNames")
    parents = spec.getattribute("footfall:parents")
    print("joints", *names)
    print("parents", *(int(p) for p in parents))
    time_rows = spec.getattribute("footfall:layout") == "time-rows"
    frames, joints = (spec.width, spec.height) if time_rows else (spec.height, spec.width)
    print("layout", "time-rows" if time_rows else "frame-rows")
    print("size", frames, joints)
    # OpenImageIO may reorder channels: always look them up by name.
    cx, cy, cz = (spec.channelindex(c) for c in ("pos.x", "pos.y", "pos.z"))
    for f in range(frames):
        for j in range(joints):
            px = pixels.getpixel(f, j) if time_rows else pixels.getpixel(j, f)
            print("pos", f, j, repr(float(px[cx])), repr(float(px[cy])), repr(float(px[cz])))
    fspec, fpixels = read_part(path, prefix + "frames")
    for f in range(frames):
        px = fpixels.getpixel(f, 0) if time_rows else fpixels.getpixel(0, f)
        values = " ".join(f"{c}={float(px[i])!r}" for i, c in enumerate(fspec.channelnames))
        print("frame", f, values)
    return 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
