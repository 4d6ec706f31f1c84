# Reads exported BVH and glTF (.glb) files with Blender's own importers and checks what Blender
# shows against the files and paths.csv (run by scripts/check-blender, which says how):
#   blender -b --factory-startup --python scripts/check-blender.py -- PATH...
# A PATH that is a directory holds avatar_<i>.bvh or crowd.glb and the paths.csv of
# `synergy simulate --out`: every .bvh / .glb in it is checked against paths.csv. A PATH that is a
# file is one walk of `synergy synthesize` (no paths.csv). Each file is imported into an empty
# scene (BVH: the importer's defaults plus update_scene_fps; glTF: the importer's defaults), and:
#   bones   the armature has a bone per ROOT/JOINT of the BVH (End Sites are no bones), or per
#           joint of the glTF skin (the joints and their "<joint>_end" nodes), with their names;
#   time    BVH: the scene's rate is 1 / Frame Time, the action's keys are frames 1..Frames;
#           glTF: Blender 3.4's importer keeps the scene's rate (24 fps) and puts each key at
#           time * fps, so each channel has the sampler's key count and its keys, divided by the
#           scene's fps, are the file's times (the input accessor, its min and max);
#   path    the root bone's head, evaluated at each frame, is paths.csv's (x_m, y_m) on Blender's
#           X, Y within 1 mm, its height on Blender's Z a standing pelvis' (0.5..1.2 m); a single
#           walk starts within 1 cm of the floor's origin and moves along +x (within 10 deg);
#   floor   no bone head, nor BVH bone tail (the End Sites), goes below Blender's Z = 0 by more
#           than 1 cm in any frame (glTF bone tails are Blender's guess, not the file's: left out);
#   facing  the rest pose faces Blender -Y (the file's +Z) with its left along +X; the pelvis'
#           forward axis (-Y turned by the Hips' rotation from rest) on the floor agrees within
#           45 deg, in every frame, with the direction of the root's travel over the frames
#           within 0.5 s (for each figure that travels more than 0.5 m);
#   mesh    (glTF) each avatar has a mesh object with vertices, parented to its armature, with an
#           Armature modifier on it, a vertex group per bone and every vertex weighted; evaluated
#           at each frame, every vertex is where its weights on the pose bones put it within 0.1 mm
#           (so the armature deforms it); its lowest vertex is reported, not checked.
# Prints one line per file and exits 1 with a message on the first failed check.
import builtins
import glob
import json
import math
import os
import re
import struct
import sys

import bpy
from mathutils import Vector

# Debian's Blender 3.4 BVH importer opens its file with mode 'rU', which Python 3.11 refuses.
_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    if isinstance(mode, str) and 'U' in mode:
        mode = mode.replace('U', '') or 'r'
    return _open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

# Its glTF importer uses numpy's `np.bool`, which Debian 12's numpy 1.24 no longer has.
try:
    import numpy
    if 'bool' not in numpy.__dict__:
        numpy.bool = bool
except ImportError:
    numpy = None

PATH_TOL_M = 1e-3
START_TOL_M = 1e-2
FLOOR_TOL_M = 1e-2
FACING_TOL_DEG = 45.0
MOVING_M = 0.5
WINDOW_S = 0.5
SKIN_TOL_M = 1e-4
FORWARD = Vector((0.0, -1.0, 0.0))  # the rest pose's forward in Blender (the file's +Z)


class CheckFailed(Exception):
    pass


def require(ok, message):
    if not ok:
        raise CheckFailed(message)


# ---- the files, read without Blender ----

def read_bvh(path):
    text = _open(path).read()
    joints = re.findall(r'^\s*(?:ROOT|JOINT)\s+(\S+)', text, re.M)
    frames = int(re.search(r'^\s*Frames:\s*(\d+)', text, re.M).group(1))
    frame_time = float(re.search(r'^\s*Frame Time:\s*([0-9.eE+-]+)', text, re.M).group(1))
    return joints, frames, frame_time


def read_glb(path):
    data = _open(path, 'rb').read()
    magic, version, length = struct.unpack_from('<III', data, 0)
    require(magic == 0x46546C67 and version == 2 and length == len(data),
            f'{path}: not a glTF 2.0 binary (magic {magic:#x}, version {version}, {length} of {len(data)} bytes)')
    gltf, binary, offset = None, b'', 12
    while offset < length:
        chunk_length, chunk_type = struct.unpack_from('<II', data, offset)
        chunk = data[offset + 8:offset + 8 + chunk_length]
        if chunk_type == 0x4E4F534A:
            gltf = json.loads(chunk)
        elif chunk_type == 0x004E4942:
            binary = chunk
        offset += 8 + chunk_length
    require(gltf is not None, f'{path}: no JSON chunk')

    def scalars(index):
        a = gltf['accessors'][index]
        require(a['componentType'] == 5126 and a['type'] == 'SCALAR', f'{path}: accessor {index} is not float scalars')
        view = gltf['bufferViews'][a['bufferView']]
        start = view.get('byteOffset', 0) + a.get('byteOffset', 0)
        return list(struct.unpack_from(f'<{a["count"]}f', binary, start))

    return gltf, scalars


def read_paths(path):
    rows = {}
    with _open(path) as f:
        header = f.readline().strip().split(',')
        require(header[:4] == ['time_s', 'avatar', 'x_m', 'y_m'], f'{path}: unexpected columns {header}')
        for line in f:
            if line.strip():
                t, a, x, y = line.split(',')[:4]
                rows.setdefault(int(a), []).append((float(t), float(x), float(y)))
    return rows


# ---- what Blender shows ----

def import_file(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if path.endswith('.bvh'):
        bpy.ops.import_anim.bvh(filepath=path, update_scene_fps=True)
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    return bpy.context.scene


def root_bone(arm):
    roots = [b for b in arm.data.bones if b.parent is None]
    require(len(roots) == 1, f'{arm.name}: {len(roots)} root bones ({[b.name for b in roots]})')
    return roots[0]


def sample(scene, armatures, frames, tails):
    """Per armature, per frame: the root head (world), the lowest Z of the bones (and its bone), the
    pelvis' forward; for its mesh, the lowest evaluated vertex and the farthest an evaluated vertex is
    from where its bone weights put it (linear blend skinning by the pose bones)."""
    out = {a.name: {'root': [], 'low': [], 'low_bone': [], 'forward': [], 'mesh_low': [], 'skin_off': []}
           for a in armatures}
    roots = {a.name: root_bone(a).name for a in armatures}
    meshes = {}
    for a in armatures:
        for o in scene.objects:
            if o.type == 'MESH' and o.parent == a:
                names = [g.name for g in o.vertex_groups]
                weights = [[(names[g.group], g.weight) for g in v.groups if g.weight > 0] for v in o.data.vertices]
                rest = [a.matrix_world.inverted() @ o.matrix_world @ v.co for v in o.data.vertices]
                meshes[a.name] = (o, weights, rest)
                break
    for frame in frames:
        whole = math.floor(frame + 1e-9)
        scene.frame_set(whole, subframe=max(0.0, frame - whole))
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for a in armatures:
            s = out[a.name]
            m = a.matrix_world
            pb = a.pose.bones[roots[a.name]]
            s['root'].append(m @ pb.head)
            low, low_bone = math.inf, None
            for p in a.pose.bones:
                for point in ((p.head, p.tail) if tails else (p.head,)):
                    z = (m @ point).z
                    if z < low:
                        low, low_bone = z, p.name
            s['low'].append(low)
            s['low_bone'].append(low_bone)
            turn = (m.to_3x3() @ pb.matrix.to_3x3()) @ (m.to_3x3() @ pb.bone.matrix_local.to_3x3()).inverted()
            s['forward'].append(turn @ FORWARD)
            if a.name in meshes:
                o, weights, rest = meshes[a.name]
                deform = {p.name: p.matrix @ p.bone.matrix_local.inverted() for p in a.pose.bones}
                ev = o.evaluated_get(depsgraph)
                me = ev.to_mesh()
                require(len(me.vertices) == len(rest), f'{o.name}: {len(me.vertices)} vertices evaluated, {len(rest)} in the mesh')
                mesh_low, off = math.inf, 0.0
                for v, w, r in zip(me.vertices, weights, rest):
                    at = ev.matrix_world @ v.co
                    mesh_low = min(mesh_low, at.z)
                    expected = Vector()
                    for g, wt in w:
                        expected += wt * (deform[g] @ r)
                    expected = m @ (expected / sum(wt for _, wt in w))
                    off = max(off, (at - expected).length)
                ev.to_mesh_clear()
                s['mesh_low'].append(mesh_low)
                s['skin_off'].append(off)
    return out


def check_rest_facing(name, arm, tip_of):
    """The rest pose faces -Y with its left along +X: the toe tips ahead of the feet, the left hip at +X."""
    b = arm.data.bones
    for side in ('L', 'R'):
        foot, tip = b.get(f'Foot_{side}'), tip_of(side)
        require(foot is not None and tip is not None, f'{name}: no Foot_{side} or toe tip among the bones')
        ahead = (tip - foot.head_local).dot(FORWARD)
        require(ahead > 0.05, f'{name}: in the rest pose the {side} toe tip is {ahead:.3f} m ahead of the foot along '
                f'Blender -Y (expected > 0.05: the figure facing -Y)')
    left = (b['UpperLeg_L'].head_local - b['UpperLeg_R'].head_local)
    require(left.x > 0.05 and abs(left.y) < 0.05,
            f'{name}: in the rest pose the left hip is at {tuple(round(v, 3) for v in left)} from the right one '
            f'(expected along +X)')


def angle_deg(a, b):
    return math.degrees(abs(math.atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y)))


def heading_deg(v):
    return math.degrees(math.atan2(v.y, v.x))


def check_motion(name, s, times, path_rows):
    """Root path (paths.csv or the walk's start and direction), floor, facing. Returns a summary dict."""
    roots = s['root']
    r = {}
    heights = [p.z for p in roots]
    require(0.5 < min(heights) and max(heights) < 1.2,
            f'{name}: the root is {min(heights):.3f}..{max(heights):.3f} m up Blender Z (expected a pelvis, 0.5..1.2)')
    if path_rows is not None:
        require(len(path_rows) == len(times), f'{name}: {len(times)} frames, paths.csv has {len(path_rows)} rows')
        worst, at = 0.0, 0
        for i, (t, (tc, x, y)) in enumerate(zip(times, path_rows)):
            require(abs(t - tc) < 1e-4, f'{name}: frame {i} at {t:.5f} s, paths.csv row at {tc:.4f} s')
            d = math.hypot(roots[i].x - x, roots[i].y - y)
            if d > worst:
                worst, at = d, i
        if worst > PATH_TOL_M:
            tc, x, y = path_rows[at]
            p = roots[at]
            raise CheckFailed(f'{name}: root at {times[at]:.3f} s is Blender ({p.x:.4f}, {p.y:.4f}), paths.csv '
                              f'({x:.4f}, {y:.4f}): {worst * 1000:.2f} mm apart (tolerance {PATH_TOL_M * 1000:.0f} mm)')
        r['path_mm'] = worst * 1000
    else:
        start = math.hypot(roots[0].x, roots[0].y)
        require(start < START_TOL_M, f'{name}: the walk starts at Blender ({roots[0].x:.4f}, {roots[0].y:.4f}), '
                f'{start * 100:.2f} cm from the floor origin (tolerance {START_TOL_M * 100:.0f} cm)')
        d = roots[-1] - roots[0]
        off = math.degrees(math.atan2(d.y, d.x))
        require(d.x > MOVING_M and abs(off) < 10,
                f'{name}: the walk moves ({d.x:.3f}, {d.y:.3f}) m on Blender X, Y ({off:.1f} deg from +x)')
        r['start_cm'] = start * 100
        r['travel'] = f'({d.x:.2f}, {d.y:.2f}) m, {off:+.1f} deg from +x'
    low = min(s['low'])
    i = s['low'].index(low)
    require(low >= -FLOOR_TOL_M, f'{name}: {s["low_bone"][i]} is {-low * 100:.2f} cm below the floor at '
            f'{times[i]:.3f} s (tolerance {FLOOR_TOL_M * 100:.0f} cm)')
    r['low_cm'] = low * 100
    r['low_bone'] = s['low_bone'][i]
    travel = (roots[-1] - roots[0]).to_2d().length
    r['travel_m'] = travel
    if travel > MOVING_M:
        dt = (times[-1] - times[0]) / max(1, len(times) - 1)
        k = max(1, round(WINDOW_S / dt))
        worst, at, total = (0.0, 0.0, 0.0), 0, 0.0
        for f in range(len(times)):
            v = (roots[min(len(times) - 1, f + k)] - roots[max(0, f - k)]).to_2d()
            fw = s['forward'][f].to_2d()
            require(fw.length > 0.5, f'{name}: at {times[f]:.3f} s the pelvis forward axis is nearly vertical '
                    f'({fw.length:.2f} of it along the floor)')
            e = angle_deg(fw, v) if v.length > 1e-3 else 0.0
            total += e
            if e > worst[0]:
                worst, at = (e, heading_deg(fw), heading_deg(v)), f
        require(worst[0] <= FACING_TOL_DEG,
                f'{name}: at {times[at]:.3f} s the pelvis faces {worst[1]:.1f} deg (from Blender +X toward +Y), the '
                f'root travels toward {worst[2]:.1f} deg: {worst[0]:.1f} deg apart (tolerance {FACING_TOL_DEG:.0f})')
        worst = worst[0]
        r['facing_deg'] = worst
        r['facing_mean_deg'] = total / len(times)
    return r


def check_bvh(path, path_rows):
    name = os.path.basename(path)
    joints, frames, frame_time = read_bvh(path)
    scene = import_file(path)
    arms = [o for o in scene.objects if o.type == 'ARMATURE']
    require(len(arms) == 1, f'{name}: {len(arms)} armatures imported')
    arm = arms[0]
    bones = [b.name for b in arm.data.bones]
    require(sorted(bones) == sorted(joints), f'{name}: {len(bones)} bones {bones}, the file has {len(joints)} '
            f'ROOT/JOINT {joints}')
    fps = scene.render.fps / scene.render.fps_base
    require(abs(fps * frame_time - 1) < 1e-6, f'{name}: scene at {fps:.6f} fps, the file {1 / frame_time:.6f}')
    action = arm.animation_data and arm.animation_data.action
    require(action is not None, f'{name}: no action on the armature')
    first, last = action.frame_range
    require((first, last) == (1, frames), f'{name}: action frames {first:g}..{last:g}, the file has {frames} (1..{frames})')
    for fc in action.fcurves:
        keys = [kp.co[0] for kp in fc.keyframe_points]
        require(keys == [1.0 + i for i in range(frames)], f'{name}: {fc.data_path}[{fc.array_index}] has '
                f'{len(keys)} keys at frames {keys[:3]}.., the file {frames} frames (1, 2, 3..)')
    check_rest_facing(name, arm, lambda side: arm.data.bones[f'Toes_{side}'].tail_local
                      if f'Toes_{side}' in arm.data.bones else None)
    times = [i * frame_time for i in range(frames)]
    s = sample(scene, [arm], [1 + i for i in range(frames)], tails=True)[arm.name]
    m = re.match(r'avatar_(\d+)\.bvh$', name)
    rows = None
    if path_rows is not None:
        require(m is not None and int(m.group(1)) in path_rows, f'{name}: no avatar of paths.csv matches the file name')
        rows = path_rows[int(m.group(1))]
    r = check_motion(name, s, times, rows)
    print(f'{name}: {len(bones)} bones = {len(joints)} ROOT/JOINT; {frames} frames at {fps:g} fps = file '
          f'({frame_time:g} s), keys {first:g}..{last:g}; ' + describe(r), flush=True)


def check_glb(path, path_rows):
    name = os.path.basename(path)
    gltf, scalars = read_glb(path)
    nodes = gltf['nodes']
    skins = gltf['skins']
    animation = gltf['animations'][0]
    inputs = sorted({sm['input'] for sm in animation['samplers']})
    require(len(inputs) == 1, f'{name}: {len(inputs)} different sampler inputs (expected one time line)')
    acc = gltf['accessors'][inputs[0]]
    times = scalars(inputs[0])
    count, t0, t1 = acc['count'], acc['min'][0], acc['max'][0]
    require(abs(times[0] - t0) < 1e-6 and abs(times[-1] - t1) < 1e-6, f'{name}: the input accessor has min/max '
            f'{t0}..{t1}, its data {times[0]}..{times[-1]}')
    scene = import_file(path)
    # Blender 3.4's importer leaves the scene's rate (factory: 24 fps) and puts a key at time * fps
    # (it ignores fps_base: 1 here), so a key's time in Blender is its frame * fps_base / fps.
    fps = scene.render.fps / scene.render.fps_base
    arms = {o.name: o for o in scene.objects if o.type == 'ARMATURE'}
    require(len(arms) == len(skins), f'{name}: {len(arms)} armatures ({sorted(arms)}) for {len(skins)} skins')
    # The armature of skin k: Blender names it after the joints' parent node (the avatar's node).
    order = []
    for k, skin in enumerate(skins):
        joints = [nodes[j]['name'] for j in skin['joints']]
        parent = next((n.get('name') for n in nodes if skin['joints'][0] in n.get('children', [])), None)
        arm = arms.get(parent) or (next(iter(arms.values())) if len(arms) == 1 else None)
        require(arm is not None, f'{name}: no armature named {parent!r} (the parent node of skin {k}); '
                f'armatures: {sorted(arms)}')
        bones = [b.name for b in arm.data.bones]
        require(sorted(bones) == sorted(joints), f'{name}: {arm.name} has {len(bones)} bones {bones}, skin {k} '
                f'{len(joints)} joints {joints}')
        action = arm.animation_data and arm.animation_data.action
        require(action is not None, f'{name}: no action on {arm.name}')
        first, last = action.frame_range
        require(abs(first - t0 * fps) < 1e-3 and abs(last - t1 * fps) < 1e-3,
                f'{name}: {arm.name} action frames {first:g}..{last:g}, the file {t0:g}..{t1:g} s at the scene\'s {fps} fps')
        for fc in action.fcurves:
            keys = [kp.co[0] / fps for kp in fc.keyframe_points]
            require(len(keys) == count, f'{name}: {arm.name} {fc.data_path}[{fc.array_index}] has {len(keys)} keys, '
                    f'the file {count}')
            worst = max(abs(a - b) for a, b in zip(keys, times))
            require(worst < 1e-4, f'{name}: {arm.name} {fc.data_path} keys {worst * 1000:.3f} ms off the file\'s times')
        check_rest_facing(f'{name} {arm.name}', arm, lambda side: arm.data.bones[f'Toes_{side}_end'].head_local
                          if f'Toes_{side}_end' in arm.data.bones else None)
        # The mesh.
        meshes = [o for o in scene.objects if o.type == 'MESH' and o.parent == arm]
        require(len(meshes) == 1, f'{name}: {arm.name} has {len(meshes)} mesh children (expected its body)')
        me = meshes[0]
        require(len(me.data.vertices) > 0, f'{name}: {me.name} has no vertices')
        mods = [md for md in me.modifiers if md.type == 'ARMATURE' and md.object == arm]
        require(mods, f'{name}: {me.name} has no Armature modifier on {arm.name}')
        groups = {g.name for g in me.vertex_groups}
        require(set(bones) <= groups, f'{name}: {me.name} has no vertex group for {sorted(set(bones) - groups)}')
        unweighted = sum(1 for v in me.data.vertices if not any(g.weight > 0 for g in v.groups))
        require(unweighted == 0, f'{name}: {me.name}: {unweighted} of {len(me.data.vertices)} vertices weigh on no bone')
        order.append((k, arm, me, len(bones), len(joints)))
    frames = [t * fps for t in times]
    samples = sample(scene, [a for _, a, _, _, _ in order], frames, tails=False)
    if path_rows is not None:
        require(len(path_rows) == len(order), f'{name}: {len(order)} avatars, paths.csv {len(path_rows)}')
    results = []
    for k, arm, me, nb, nj in order:
        s = samples[arm.name]
        rows = None
        if path_rows is not None:
            m = re.match(r'avatar_(\d+)$', arm.name)
            require(m is not None and int(m.group(1)) in path_rows, f'{name}: armature {arm.name} is no avatar of paths.csv')
            rows = path_rows[int(m.group(1))]
        r = check_motion(f'{name} {arm.name}', s, times, rows)
        off = max(s['skin_off'])
        require(off < SKIN_TOL_M, f'{name}: {me.name} (evaluated) is {off * 1000:.2f} mm from where its weights on '
                f'{arm.name}\'s pose bones put it (tolerance {SKIN_TOL_M * 1000:.1f} mm): not deformed by its armature')
        r['mesh'] = (len(me.data.vertices), off * 1000, min(s['mesh_low']) * 100)
        results.append((arm.name, r))
    print(f'{name}: {len(order)} armature(s) of {order[0][3]} bones = skin joints; {count} keys at the file\'s '
          f'{t0:g}..{t1:g} s ({(count - 1) / (t1 - t0):g} fps), Blender frames {t0 * fps:g}..{t1 * fps:g} at the '
          f'scene\'s {fps:g} fps; ' + describe_all(results), flush=True)


def describe(r):
    parts = []
    if 'path_mm' in r:
        parts.append(f'root path vs paths.csv {r["path_mm"]:.3f} mm')
    if 'start_cm' in r:
        parts.append(f'start {r["start_cm"]:.2f} cm from origin, travel {r["travel"]}')
    parts.append(f'lowest {r["low_cm"]:+.2f} cm ({r["low_bone"]})')
    if 'facing_deg' in r:
        parts.append(f'facing worst {r["facing_deg"]:.1f} deg, mean {r["facing_mean_deg"]:.1f} deg')
    else:
        parts.append(f'facing not checked (travels {r["travel_m"]:.2f} m)')
    if 'mesh' in r:
        n, off, low = r['mesh']
        parts.append(f'mesh {n} vertices, skinning off {off:.3f} mm, lowest vertex {low:+.2f} cm')
    return ', '.join(parts)


def describe_all(results):
    if len(results) == 1:
        return describe(results[0][1])
    worst = lambda key: max((r[key], a) for a, r in results if key in r)
    parts = []
    if any('path_mm' in r for _, r in results):
        v, a = worst('path_mm')
        parts.append(f'root path vs paths.csv worst {v:.3f} mm ({a})')
    v, a = min((r['low_cm'], f'{a} {r["low_bone"]}') for a, r in results)
    parts.append(f'lowest {v:+.2f} cm ({a})')
    if any('facing_deg' in r for _, r in results):
        v, a = worst('facing_deg')
        n = sum('facing_deg' in r for _, r in results)
        parts.append(f'facing worst {v:.1f} deg ({a}; {n} of {len(results)} moving)')
    n = {r['mesh'][0] for _, r in results}
    off, a = max((r['mesh'][1], a) for a, r in results)
    low, b = min((r['mesh'][2], a) for a, r in results)
    parts.append(f'meshes {"/".join(map(str, sorted(n)))} vertices, skinning off worst {off:.3f} mm ({a}), '
                 f'lowest vertex {low:+.2f} cm ({b})')
    return ', '.join(parts)


def main():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    if not argv:
        print('usage: blender -b --factory-startup --python check-blender.py -- DIR|FILE...', file=sys.stderr)
        sys.exit(2)
    require(numpy is not None, 'numpy: not importable in Blender (apt-get install python3-numpy): the glTF importer needs it')
    checked = 0
    for arg in argv:
        if os.path.isdir(arg):
            paths_csv = os.path.join(arg, 'paths.csv')
            require(os.path.isfile(paths_csv), f'{arg}: no paths.csv')
            rows = read_paths(paths_csv)
            files = sorted(glob.glob(os.path.join(arg, '*.bvh')) + glob.glob(os.path.join(arg, '*.glb')))
            require(files, f'{arg}: no .bvh or .glb files')
            if any(f.endswith('.bvh') for f in files):
                n = sum(f.endswith('.bvh') for f in files)
                require(n == len(rows), f'{arg}: {n} BVH files, paths.csv has {len(rows)} avatars')
        else:
            rows, files = None, [arg]
        for f in files:
            (check_bvh if f.endswith('.bvh') else check_glb)(f, rows)
            checked += 1
    print(f'check-blender: OK ({checked} files read by Blender {bpy.app.version_string})')


try:
    main()
except CheckFailed as e:
    print(f'check-blender: FAILED: {e}', file=sys.stderr, flush=True)
    sys.stdout.flush()
    os._exit(1)
except Exception:
    import traceback
    traceback.print_exc()
    print('check-blender: FAILED: an error in the check (above)', file=sys.stderr, flush=True)
    os._exit(1)
