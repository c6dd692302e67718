# Run by test_blender.cpp: blender -b --python blender_import.py -- FILE.bvh BONES FRAMES [EXPECT.txt [EXPORT.bvh]]
# Imports a BVH headless and checks the armature's bone count, the frame range and, when given,
# joint positions: EXPECT.txt lines "frame(0-based) joint x y z" in the BVH's own axes and units;
# then exports the armature again as EXPORT.bvh (a BVH written by another tool, for the reader).
import builtins
import sys

# Debian's Blender 3.4 BVH importer opens files with mode 'rU', which Python 3.11 rejects.
_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    if isinstance(mode, str) and "U" in mode:
        mode = mode.replace("U", "")
    return _open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

import bpy  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:]
path, want_bones, want_frames = argv[0], int(argv[1]), int(argv[2])
expect = argv[3] if len(argv) > 3 else None
export = argv[4] if len(argv) > 4 else None
bpy.ops.wm.read_factory_settings(use_empty=True)
# The importer only ever extends the scene's end frame: start from 1 so it sets the clip's range.
bpy.context.scene.frame_start = 1
bpy.context.scene.frame_end = 1
bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True, update_scene_duration=True)
arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
if len(arms) != 1:
    print("PUPPETRY_BLENDER_FAIL armatures=%d" % len(arms))
    sys.exit(3)
arm = arms[0]
scene = bpy.context.scene
bones = len(arm.data.bones)
action = arm.animation_data.action if arm.animation_data else None
frame_range = tuple(action.frame_range) if action else (0, 0)
print("PUPPETRY_BLENDER bones=%d scene_frames=%d..%d action_range=%s fps=%.3f"
      % (bones, scene.frame_start, scene.frame_end, frame_range, scene.render.fps / scene.render.fps_base))
# N BVH frames are keyed on Blender frames 1..N; the scene range the importer sets is 1..N+1
# (Blender 3.4), 1..N is accepted too.
ok = bones == want_bones and scene.frame_start == 1 and scene.frame_end in (want_frames, want_frames + 1)
ok = ok and action is not None and int(round(frame_range[1] - frame_range[0])) + 1 in (want_frames, want_frames + 1)
worst = 0.0
checked = 0
if ok and expect:
    # The importer turns BVH's Y-up into Blender's Z-up: Blender (X, Y, Z) = BVH (x, -z, y).
    for line in open(expect):
        f, name, x, y, z = line.split()
        scene.frame_set(int(f) + 1)
        head = arm.matrix_world @ arm.pose.bones[name].head
        got = (head[0], head[2], -head[1])
        worst = max(worst, max(abs(a - float(b)) for a, b in zip(got, (x, y, z))))
        checked += 1
    print("PUPPETRY_BLENDER joints checked=%d worst difference=%.6f file units" % (checked, worst))
    ok = checked > 0 and worst < 0.1  # 1 mm in centimetres
if ok and export:
    bpy.ops.object.select_all(action="DESELECT")
    arm.select_set(True)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.export_anim.bvh(filepath=export, frame_start=1, frame_end=want_frames)
    print("PUPPETRY_BLENDER exported %s" % export)
print("PUPPETRY_BLENDER_OK" if ok else "PUPPETRY_BLENDER_FAIL")
sys.exit(0 if ok else 3)
