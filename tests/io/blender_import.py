# Run by test_blender.cpp: blender -b --python blender_import.py -- FILE.bvh BONES FRAMES
# Imports a BVH headless and checks the armature's bone count and the scene's frame range.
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
bpy.ops.wm.read_factory_settings(use_empty=True)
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
# Blender's frame range for N BVH frames is 1..N+1 (it keys frame 1 .. N and extends the end by one).
ok = bones == want_bones and scene.frame_start == 1 and scene.frame_end in (want_frames, want_frames + 1)
ok = ok and action is not None and int(round(frame_range[1] - frame_range[0])) + 1 in (want_frames, want_frames + 1)
print("PUPPETRY_BLENDER_OK" if ok else "PUPPETRY_BLENDER_FAIL")
sys.exit(0 if ok else 3)
