# Footfall run configuration: the reference.
#
# Every key the loader knows appears here with its default value (the defaults live in
# code, pipeline/config.h; tests/pipeline/config_test.cpp fails if this file and the code
# disagree). Copy the keys you need: everything except retarget.targets is optional.
#
# Rules that hold everywhere:
# - Unknown keys are errors (with a "did you mean" hint), and so are wrong types,
#   out-of-range numbers and unknown values. The whole file is checked before any clip is
#   read; every error names its key path (e.g. retarget.targets[2].segments.thigh) and
#   its line and column here.
# - Relative paths (input roots, target files, ASF skeletons, outputs.dir) resolve against
#   the folder of THIS file, not the working directory. Paths given on the command line
#   (--input, --out) resolve against the working directory.
# - "auto" means "no opinion": detect from the file, or inherit from a less specific level.
# - Lengths are metres and speeds metres per second after normalisation (Y up, ground y = 0).

# Config format version. Optional; must be 1.
version: 1

inputs:
  # Clip settings for every clip. A root's settings (inputs.roots) override these, and
  # file overrides (inputs.files) override both, setting by setting; joint maps merge role
  # by role.
  clip:
    # Metres per file length unit: auto (the unit the file states, e.g. ASF `:units`, else
    # guessed from the skeleton's size), m, cm, mm, inch, ft, cmu (CMU ASF units: 1/0.45
    # inch = 0.056444 m), or a number of metres per unit, e.g. 0.01.
    units: auto
    # The file's up axis: auto, y, z, -y, -z, x, -x.
    up_axis: auto
    # Capture frame rate (frames per second), overriding the file's frame time: auto (the
    # header) or a number. CMU subjects 60, 75, 87 and 88 say 120 fps but are 60.
    fps: auto
    # Joint names for the leg roles, where detection by name fails. Roles: left.hip,
    # left.knee, left.ankle, left.toe, left.toe_tip and right.* the same; each takes a
    # joint name or auto (detect). Default: every role auto (an empty mapping). (The
    # `&every_role_auto` anchor lets the examples below repeat this mapping as
    # `*every_role_auto`.)
    joint_map: &every_role_auto
      left.hip: auto
      left.knee: auto
      left.ankle: auto
      left.toe: auto
      left.toe_tip: auto
      right.hip: auto
      right.knee: auto
      right.ankle: auto
      right.toe: auto
      right.toe_tip: auto
    # Leading converter frames (T-pose, blank frames) to drop: auto (detected) or a count.
    trim_converter_frames: auto
    # How translation channels combine with a joint's OFFSET: auto (detected), add (the
    # channels add to the OFFSET, most files) or replace (they are the full translation).
    translation: auto
    # The ASF skeleton of AMC files: auto (the .asf beside the .amc named by its subject,
    # 02_01.amc -> 02.asf, else the only .asf in that folder) or a path to an .asf file.
    asf_skeleton: auto
  # Folders to scan (no default; `footfall run --input DIR` replaces this list). An entry
  # is a folder, or a mapping with `path` plus any clip setting for the clips below it
  # (the keys of inputs.clip). Example entries: a plain folder, then one with settings.
  roots:
    - ../data
    - path: ../more-data
      units: auto
      up_axis: auto
      fps: auto
      joint_map: *every_role_auto
      trim_converter_frames: auto
      translation: auto
      asf_skeleton: auto
  # Which files under each root to read: globs on the path relative to the root.
  # '*' and '?' stay inside one folder level, '**/' spans any number of levels.
  globs: ["**/*.bvh", "**/*.amc"]
  # Which readers may run: bvh, asf-amc (an .amc motion with its .asf skeleton).
  formats: [bvh, asf-amc]
  # Per-file overrides, applied in order (later matches win). `match` (required) is a glob
  # on the path relative to the file's root; the other keys are the clip settings above.
  # Default: none. Example entry:
  files:
    - match: "**/75_*.bvh"
      units: auto
      up_axis: auto
      fps: auto
      joint_map: *every_role_auto
      trim_converter_frames: auto
      translation: auto
      asf_skeleton: auto

normalise:
  # Resample every clip to this frame rate (frames per second, up to 1000), or none to
  # keep each clip's own rate.
  resample_fps: none

retarget:
  # The target skeletons (required, at least one). Each entry is exactly ONE of file,
  # segments, preset, sample, plus an optional `name` (letters, digits, '.', '_', '-';
  # names output files and must be unique; default: the file's stem, the preset's name,
  # segments-<index> or sample-<index>). Example entries, one of each kind:
  targets:
    # A skeleton file (.bvh or .asf): its segment lengths become the target's. `units`
    # and `joint_map` read the file as the clip settings above do (file targets only).
    - name: bandai
      file: ../data/target.bvh
      units: auto
      joint_map: *every_role_auto
    # A proportion spec: the target-spec language of `footfall retarget --target` as a
    # mapping (docs/method.md). Each segment is its OWN factor of the source's length (a
    # number, or {factor: F}) or an absolute length (0.5m, or {length_m: L}, metres).
    # Segments: thigh, shin, foot, toe, pelvis_width, spine, neck_head, upper_arm,
    # forearm, hand. `uniform` (a factor, or leg-ratio: the target's leg length over the
    # source's; default 1.0) applies to the segments NOT given: {uniform: 0.6, thigh: 0.5}
    # makes the thigh half the source's and every other bone 60 %, exactly as
    # --target thigh=0.5,uniform=0.6 does.
    - name: long-shin
      segments:
        uniform: 1.0
        thigh: 1.0
        shin: {length_m: 0.5}
        foot: {factor: 1.0}
        toe: 1.0
        pelvis_width: 1.0
        spine: 1.0
        neck_head: 1.0
        upper_arm: 1.0
        forearm: 1.0
        hand: 1.0
    # A named preset, each a named spec of the same language (core/proportions.h,
    # `footfall retarget --help`): identity (the source itself), paper-table1 (the
    # paper's Table 1 target: thigh=0.195m,shin=0.341m,uniform=leg-ratio), uniform-60,
    # uniform-80, uniform-120 (every bone at that percentage), long-legs, short-legs,
    # long-shins, child.
    - preset: paper-table1
    # Random proportions for augmentation: `count` (required, 1..100000) targets drawn
    # from `seed` by core's sampler (truncated normals, |z| <= 2; see core::SampleSpec in
    # core/proportions.h). Per target: one overall body size, centred on
    # (uniform_min + uniform_max) / 2 and kept within [uniform_min, uniform_max]; per
    # segment a factor of that size times (1 + segment_sigma z); thigh and shin factors
    # are kept within [uniform_min * segment_min, uniform_max * segment_max]
    # (segment_min in (0, 1], segment_max >= 1). symmetric: left and right share a draw.
    # The same seed gives the same targets on every platform.
    - sample:
        count: 4
        seed: 0
        uniform_min: 0.8
        uniform_max: 1.2
        segment_sigma: 0.05
        segment_min: 0.8
        segment_max: 1.2
        symmetric: true
  # Methods to run, each on every target: copy (rotations copied, root unchanged),
  # root-scale (copy + root path scaled, Eq. 2), limb-vector (the paper's six steps),
  # contact-lock (limb-vector with the source's planted feet held still; docs/method.md).
  methods: [limb-vector]
  # Step f (ground matching) variants for limb-vector and contact-lock: paper (Eq. 6 literally: minimum
  # toe-point heights over the clip) and/or robust (insensitive to a single glitch
  # frame). Methods without step f run once whatever this lists.
  ground_match: [robust]
  # Height of the ground plane (metres, Y up, after normalisation), or auto for a per-clip
  # floor estimate (the lowest foot points).
  ground_height_m: 0.0
  # Scale the root path horizontally about the first frame's root instead of the origin,
  # so the clip starts where the source started.
  anchor_first_frame: false

# Distortion thresholds (see docs/metrics.md). Metres and metres per second, independent
# of the frame rate; every value must be positive.
metrics:
  # A source foot point within this height of its contact height...
  contact_height_m: 0.05
  # ...and moving slower than this is in contact.
  contact_speed_m_s: 0.3
  # A target foot point this far below its expected contact height: penetration.
  penetration_m: 0.03
  # This far above it while the source foot is in contact: floating.
  floating_m: 0.03
  # Horizontal speed of a foot in contact above this: sliding.
  sliding_speed_m_s: 0.25
  # Root this far (horizontally) from the scaled source root path: drift.
  drift_m: 0.05

outputs:
  # Output folder (created if absent).
  dir: out
  # What to write per clip and target: tensor (EXR training tensor), trajectory (EXR
  # trajectory image), bvh (the retargeted clip), stats (per-clip statistics); opt-in, not
  # in the default: npz (NumPy archive per target x method, OUT/<id>/<target>/<method>/
  # motion.npz; docs/python.md) and humanml3d (OUT/humanml3d/, below).
  artefacts: [tensor, trajectory, bvh, stats]
  # Where a clip's artefacts go: per-clip (OUT/<id>/motion.exr, trajectory.exr and
  # stats.json hold every target x method; the BVH stays one file per target x method,
  # OUT/<id>/<target>/<method>/retargeted.bvh) or per-item (one file per artefact, target
  # and method under OUT/<id>/<target>/<method>/). docs/formats.md, "Output layouts".
  layout: per-clip
  exr:
    # EXR pixel type: float or half.
    pixel_type: float
    # EXR compression: none, zip, zips, piz, rle.
    compression: zip
    # Motion tensor layout: time-rows (a scanline per joint, frames along x: ZIP
    # compresses along time) or frame-rows (a scanline per frame, the format-1 layout).
    tensor_layout: time-rows
  # The humanml3d artefact (docs/python.md, "The humanml3d artefact"): OUT/humanml3d/ laid
  # out as HumanML3D's. Written into the canonical config only when the artefact is listed
  # or a value here differs from its default.
  humanml3d:
    # Which joints are the 22 SMPL joints: auto (per clip, the first preset whose joints the
    # skeleton has), a preset (cmu-bvh, cmu-bvh-max, cmu-asf, bandai), or a mapping of all
    # 22 SMPL names (pelvis, left_hip, ..., right_wrist) to a joint name or to a list of two
    # joint names (their midpoint), e.g. {pelvis: Hips, spine2: [Spine, Chest], ...}.
    joint_map: auto
    # own (each target keeps its proportions: HumanML3D's uniform_skeleton step skipped) or
    # uniform (every clip put on `skeleton`, as HumanML3D puts every clip on its 000021's).
    proportions: own
    # With proportions uniform: a .bvh or .asf skeleton (its bone lengths, through the joint
    # map) or a .npy of joints (frames x 22 x 3; frame 0, as HumanML3D takes 000021's).
    skeleton: none
    # train/val/test by source clip, every body of a clip in one split: a clip goes to test
    # with probability test_fraction, to val with val_fraction (a hash of the seed and its
    # id: adding clips moves none of the others).
    split_seed: 0
    val_fraction: 0.05
    test_fraction: 0.15

run:
  # Worker threads; 0 = every hardware thread (`--threads N` overrides).
  threads: 0
  # Clips between scan and record at once (bounds memory), at least 1.
  max_clips_in_flight: 8
  # Stop scheduling clips after the first failure (the run still exits 1).
  fail_fast: false
  # Skip clips whose input files and config hash are unchanged since the last run.
  incremental: false

limits:
  # A clip with more source frames (after trimming and resampling) fails at stage
  # "limits" instead of being converted; 0 = no limit.
  frames_per_clip: 0
  # A clip still running this many wall seconds after its parse began fails at stage
  # "limits"; checked before each target x method and before its files are written (a step
  # already running is not interrupted); 0 = no limit.
  seconds_per_clip: 0
