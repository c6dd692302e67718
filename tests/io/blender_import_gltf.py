# Run by test_gltf.cpp: blender -b --factory-startup --python blender_import_gltf.py -- FILE.glb BONES FRAMES ROOT_TRAVEL
# Imports a puppetry .glb with Blender's glTF importer (needs python3-numpy) at 30 fps and checks the
# armature's bone count, the number of keys on the root's translation and the root's horizontal
# travel (metres, within 1 cm).
import sys

import numpy

# Debian's Blender 3.4 glTF importer uses numpy.bool, which numpy 1.24 (Debian 12) removed.
if not hasattr(numpy, "bool") or numpy.bool is not bool:
    try:
        numpy.bool = bool
    except Exception:
        pass

import bpy  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:]
path, want_bones, want_frames, want_travel = argv[0], int(argv[1]), int(argv[2]), float(argv[3])
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 30
scene.render.fps_base = 1.0
bpy.ops.import_scene.gltf(filepath=path)
arms = [o for o in bpy.data.objects if o.type == "ARMATURE"]
if len(arms) != 1:
    print("PUPPETRY_BLENDER_FAIL armatures=%d" % len(arms))
    sys.exit(3)
arm = arms[0]
bones = len(arm.data.bones)
action = arm.animation_data.action if arm.animation_data else None
root = [b for b in arm.data.bones if b.parent is None][0].name
keys = []
if action:
    for fc in action.fcurves:
        if fc.data_path == 'pose.bones["%s"].location' % root and fc.array_index == 0:
            keys = [k.co[0] for k in fc.keyframe_points]
travel = 0.0
prev = None
for f in keys:
    scene.frame_set(int(round(f)))
    bpy.context.view_layer.update()
    head = arm.matrix_world @ arm.pose.bones[root].head
    if prev is not None:
        travel += ((head[0] - prev[0]) ** 2 + (head[1] - prev[1]) ** 2) ** 0.5  # Blender is Z-up: XY is the floor
    prev = head.copy()
print("PUPPETRY_BLENDER bones=%d keys=%d root_travel=%.4f m (want %d bones, %d frames, %.4f m)"
      % (bones, len(keys), travel, want_bones, want_frames, want_travel))
ok = bones == want_bones and len(keys) == want_frames and abs(travel - want_travel) < 0.01
print("PUPPETRY_BLENDER_OK" if ok else "PUPPETRY_BLENDER_FAIL")
sys.exit(0 if ok else 3)
