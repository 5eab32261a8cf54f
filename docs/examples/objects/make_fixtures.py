#!/usr/bin/env python3
"""Writes the three example objects of this folder (ajar's own, CC0): one per convention that
other projects publish cabinets in. Run it from this folder; it overwrites the files.

* kitchen_cabinet_description/: a ROS package (package.xml, urdf/ beside meshes/), z-up, x
  forward, package:// mesh URIs, OBJ meshes with MTL colours: a carcass of boards, a door pair
  with raised panels and D-pulls near the middle.
* partnet_dresser/: PartNet-Mobility's layout (mobility.urdf, textured_objs/original-N.obj one
  per part, semantics.txt), y-up, normalised size (mobility.import.toml says up = "y" and the
  scale), limits without velocity, visuals named by part (drawer_front-N, handle-N), drawer fronts
  textured (images/texture_0.png through the MTL's map_Kd, as PartNet ships its textures).
* cupboard.urdf: plain URDF primitives (boxes and cylinders): a door with a knob near its top
  corner and a drawer with a bar along its top edge, layouts the room generator does not make.
"""
import math
import os
import struct
import zlib


def box(c, s):
    """Eight corners and six quads (counter-clockwise from outside) of a box centre c, size s."""
    (cx, cy, cz), (sx, sy, sz) = c, s
    v = [(cx + dx * sx / 2, cy + dy * sy / 2, cz + dz * sz / 2)
         for dx in (-1, 1) for dy in (-1, 1) for dz in (-1, 1)]
    # index = 4*ix + 2*iy + iz
    f = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return v, f


def prism(c, radius, length, axis, sides=12):
    """A cylinder as a prism along axis (0, 1 or 2)."""
    v, f = [], []
    for end in (-1, 1):
        for k in range(sides):
            a = 2 * math.pi * k / sides
            p = [0.0, 0.0, 0.0]
            p[axis] = end * length / 2
            p[(axis + 1) % 3] = radius * math.cos(a)
            p[(axis + 2) % 3] = radius * math.sin(a)
            v.append(tuple(c[i] + p[i] for i in range(3)))
    for k in range(sides):
        n = (k + 1) % sides
        f.append((k, n, sides + n, sides + k))
    f.append(tuple(reversed(range(sides))))
    f.append(tuple(range(sides, 2 * sides)))
    return v, f


def write_obj(path, parts, mtllib=None, textured=()):
    """parts: [(material or None, (vertices, faces))]; faces of a material in `textured` get
    texture coordinates, each face's corners mapped over the whole image."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as out:
        out.write("# ajar example object (CC0), written by make_fixtures.py\n")
        if mtllib:
            out.write(f"mtllib {mtllib}\n")
        base, base_t = 0, 0
        for material, (v, f) in parts:
            if material:
                out.write(f"usemtl {material}\n")
            for p in v:
                out.write("v %.5f %.5f %.5f\n" % p)
            for face in f:
                if material in textured and len(face) == 4:
                    for uv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        out.write("vt %d %d\n" % uv)
                    out.write("f " + " ".join(f"{base + i + 1}/{base_t + k + 1}"
                                              for k, i in enumerate(face)) + "\n")
                    base_t += 4
                else:
                    out.write("f " + " ".join(str(base + i + 1) for i in face) + "\n")
            base += len(v)


def write_png(path, width, height, pixel):
    """An 8-bit RGB PNG of pixel(x, y) -> (r, g, b), with the standard library only."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    rows = b"".join(b"\x00" + bytes(c for x in range(width) for c in pixel(x, y))
                    for y in range(height))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n")
        out.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        out.write(chunk(b"IDAT", zlib.compress(rows, 9)))
        out.write(chunk(b"IEND", b""))


def walnut_grain(x, y):
    """Light walnut with dark grain lines running along the image's width."""
    wave = math.sin(0.45 * y + 1.7 * math.sin(0.09 * x) + 0.6 * math.sin(0.31 * x + y * 0.05))
    dark = 0.5 + 0.5 * wave ** 9 if wave > 0 else 0.5
    shade = 0.78 + 0.22 * (dark - 0.5) * 2 - 0.12 * ((x * 7 + y * 13) % 5) / 5
    return tuple(max(0, min(255, int(c * shade))) for c in (176, 124, 82))


def write_mtl(path, colours, textures=None):
    with open(path, "w") as out:
        for name, (r, g, b) in colours.items():
            out.write(f"newmtl {name}\nKd {r} {g} {b}\n")
            if textures and name in textures:
                out.write(f"map_Kd {textures[name]}\n")


def carcass_boards(w, d, h, t, front_x):
    """A carcass open at +x (its face at x = front_x): sides, top, bottom, back (x forward)."""
    back = front_x - d
    mid = front_x - d / 2
    return [
        box((mid, -w / 2 + t / 2, h / 2), (d, t, h)),
        box((mid, w / 2 - t / 2, h / 2), (d, t, h)),
        box((mid, 0, h - t / 2), (d, w, t)),
        box((mid, 0, t / 2), (d, w, t)),
        box((back + t / 2, 0, h / 2), (t, w, h)),
    ]


def kitchen_cabinet():
    pkg = "kitchen_cabinet_description"
    os.makedirs(f"{pkg}/urdf", exist_ok=True)
    with open(f"{pkg}/package.xml", "w") as out:
        out.write('<?xml version="1.0"?>\n<package format="3">\n  <name>kitchen_cabinet_description'
                  '</name>\n  <version>0.1.0</version>\n  <description>ajar example: a base '
                  'cabinet with a door pair</description>\n  <maintainer email="ajar@example.org">'
                  'ajar</maintainer>\n  <license>CC0-1.0</license>\n</package>\n')
    os.makedirs(f"{pkg}/meshes", exist_ok=True)
    write_mtl(f"{pkg}/meshes/cabinet.mtl", {
        "white_laminate": (0.82, 0.82, 0.8), "sage_paint": (0.32, 0.42, 0.33),
        "sage_dark": (0.26, 0.35, 0.27), "steel": (0.62, 0.62, 0.64)})
    w, d, h, t = 0.8, 0.56, 0.72, 0.018
    write_obj(f"{pkg}/meshes/carcass.obj",
              [("white_laminate", b) for b in carcass_boards(w, d, h, t, 0.0)], "cabinet.mtl")
    # A door in its own frame: hinge edge at y = 0, the door extending toward +y (left door) or
    # -y (right door), 0.397 wide, its back on x = 0. A raised panel: a 2 cm slab with a centre
    # standing 6 mm proud of it.
    dw, dh = 0.397, 0.70
    for side, sign in (("left", 1), ("right", -1)):
        door = [("sage_paint", box((0.01, sign * dw / 2, dh / 2), (0.02, dw, dh))),
                ("sage_dark", box((0.023, sign * dw / 2, dh / 2), (0.006, dw - 0.14, dh - 0.14)))]
        write_obj(f"{pkg}/meshes/door_{side}.obj", door, "cabinet.mtl")
    # A D-pull: a vertical bar 0.16 m on two posts, 3.5 cm proud, in its own frame at its middle.
    pull = [("steel", prism((0.035, 0, 0), 0.006, 0.16, 2)),
            ("steel", prism((0.017, 0, 0.07), 0.004, 0.034, 0)),
            ("steel", prism((0.017, 0, -0.07), 0.004, 0.034, 0))]
    write_obj(f"{pkg}/meshes/d_pull.obj", pull, "cabinet.mtl")
    mesh = f"package://{pkg}/meshes"
    doors = ""
    # +y is the right hand of someone facing the cabinet; a door opens outward for positive
    # angles about its axis.
    for side, y0, axis, pull_y in (("left", -w / 2 + 0.002, "0 0 -1", dw - 0.04),
                                   ("right", w / 2 - 0.002, "0 0 1", -(dw - 0.04))):
        doors += f"""
  <link name="{side}_door">
    <inertial><mass value="2.4"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
    <visual name="{side}_door_panel"><geometry><mesh filename="{mesh}/door_{side}.obj"/></geometry></visual>
    <collision><geometry><mesh filename="{mesh}/door_{side}.obj"/></geometry></collision>
  </link>
  <link name="{side}_door_handle">
    <visual><geometry><mesh filename="{mesh}/d_pull.obj"/></geometry></visual>
    <collision><geometry><mesh filename="{mesh}/d_pull.obj"/></geometry></collision>
  </link>
  <joint name="{side}_door_handle_mount" type="fixed">
    <origin xyz="0.02 {pull_y:.4f} 0.52"/><parent link="{side}_door"/><child link="{side}_door_handle"/>
  </joint>
  <joint name="{side}_door_hinge" type="revolute">
    <origin xyz="0.0 {y0:.4f} 0.01"/>
    <parent link="carcass"/><child link="{side}_door"/>
    <axis xyz="{axis}"/>
    <limit lower="0" upper="1.9" effort="5" velocity="1"/>
    <dynamics damping="0.4" friction="0.15"/>
  </joint>"""
    urdf = f"""<?xml version="1.0"?>
<!-- ajar example (CC0): a base cabinet with a door pair, in ROS package layout. Written by
     docs/examples/objects/make_fixtures.py. x forward (the face), z up. -->
<robot name="kitchen_cabinet">
  <material name="laminate"><color rgba="0.82 0.82 0.8 1"/></material>
  <link name="base_link"/>
  <link name="carcass">
    <visual><geometry><mesh filename="{mesh}/carcass.obj"/></geometry><material name="laminate"/></visual>
    <collision><origin xyz="{-d / 2} 0 {h / 2}"/><geometry><box size="{d} {w} {h}"/></geometry></collision>
  </link>
  <joint name="base_to_carcass" type="fixed"><parent link="base_link"/><child link="carcass"/></joint>{doors}
</robot>
"""
    with open(f"{pkg}/urdf/kitchen_cabinet.urdf", "w") as out:
        out.write(urdf)


def partnet_dresser():
    """Y-up, the face toward +z, sizes normalised so the whole is 1 unit tall."""
    root = "partnet_dresser"
    objs = f"{root}/textured_objs"
    os.makedirs(objs, exist_ok=True)
    # As PartNet-Mobility ships its textures: images/ beside textured_objs/, named by the MTL.
    write_png(f"{root}/images/texture_0.png", 64, 64, walnut_grain)
    write_mtl(f"{objs}/dresser.mtl", {"walnut": (0.36, 0.22, 0.13), "walnut_light": (0.48, 0.31, 0.18),
                                       "pine": (0.75, 0.6, 0.42), "brass": (0.75, 0.6, 0.28)},
              {"walnut_light": "../images/texture_0.png"})
    w, d, h, t = 0.9, 0.5, 1.0, 0.02

    def yup(c):
        # x forward, y left-right, z up (the helpers' frame) -> PartNet's x right, y up, z forward.
        x, y, z = c
        return (y, z, x)

    def yup_box(c, s):
        v, f = box(c, s)
        # The axis swap keeps handedness (a cyclic permutation), so the winding stays outward.
        return [yup(p) for p in v], f

    def yup_prism(c, r, length, axis):
        v, f = prism(c, r, length, axis, 10)
        return [yup(p) for p in v], f

    carcass = [("walnut", (lambda b: ([yup(p) for p in b[0]], b[1]))(b))
               for b in carcass_boards(w, d, h, t, 0.0)]
    write_obj(f"{objs}/original-1.obj", carcass, "dresser.mtl")
    links, semantics, n = "", ["link_0 free dresser_body"], 2
    for k in range(3):
        zc = 0.18 + 0.3 * k
        fh = 0.28
        fw = w - 0.02
        front = [("walnut_light", yup_box((0.01, 0, 0), (0.02, fw, fh)))]
        tray_d = d - 0.06
        tray = [("pine", yup_box((-tray_d / 2, -fw / 2 + 0.04, -0.01), (tray_d, 0.012, fh - 0.06))),
                ("pine", yup_box((-tray_d / 2, fw / 2 - 0.04, -0.01), (tray_d, 0.012, fh - 0.06))),
                ("pine", yup_box((-tray_d / 2, 0, -fh / 2 + 0.03), (tray_d, fw - 0.08, 0.012))),
                ("pine", yup_box((-tray_d + 0.006, 0, -0.01), (0.012, fw - 0.08, fh - 0.06)))]
        # One knob in the middle (two would be merged into one wide "handle" by the importer).
        knobs = [("brass", yup_prism((0.04, 0.0, 0.0), 0.018, 0.02, 0)),
                 ("brass", yup_prism((0.025, 0.0, 0.0), 0.006, 0.012, 0))]
        write_obj(f"{objs}/original-{n}.obj", front, "dresser.mtl", textured=("walnut_light",))
        write_obj(f"{objs}/original-{n + 1}.obj", tray, "dresser.mtl")
        write_obj(f"{objs}/original-{n + 2}.obj", knobs, "dresser.mtl")
        links += f"""
  <link name="link_{k + 1}">
    <visual name="drawer_front-{n}"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n}.obj"/></geometry></visual>
    <visual name="drawer_box-{n + 1}"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n + 1}.obj"/></geometry></visual>
    <visual name="handle-{n + 2}"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n + 2}.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n}.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n + 1}.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-{n + 2}.obj"/></geometry></collision>
  </link>
  <joint name="joint_{k}" type="prismatic">
    <origin xyz="0 {zc:.3f} 0"/>
    <axis xyz="0 0 1"/>
    <child link="link_{k + 1}"/>
    <parent link="link_0"/>
    <limit lower="0" upper="{0.8 * tray_d:.3f}"/>
  </joint>"""
        semantics.append(f"link_{k + 1} slider drawer")
        n += 3
    urdf = f"""<?xml version="1.0" ?>
<!-- ajar example (CC0) in PartNet-Mobility's layout: y up, the face toward +z, normalised to
     1 unit tall, limits without velocity. Written by docs/examples/objects/make_fixtures.py. -->
<robot name="partnet_dresser">
  <link name="base"/>
  <link name="link_0">
    <visual name="dresser_body-1"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-1.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-1.obj"/></geometry></collision>
  </link>
  <joint name="joint_base" type="fixed"><origin rpy="0 0 0" xyz="0 0 0"/><child link="link_0"/><parent link="base"/></joint>{links}
</robot>
"""
    with open(f"{root}/mobility.urdf", "w") as out:
        out.write(urdf)
    with open(f"{root}/semantics.txt", "w") as out:
        out.write("\n".join(semantics) + "\n")
    with open(f"{root}/mobility.import.toml", "w") as out:
        out.write("# PartNet-Mobility files are y-up and normalised: this dresser is 0.85 m tall.\n"
                  'up = "y"\nscale = 0.85\n')


def cupboard():
    w, d, h, t = 0.6, 0.45, 0.95, 0.018
    boards = carcass_boards(w, d, h, t, 0.0)
    visuals = ""
    for (v, _f) in boards:
        xs, ys, zs = zip(*v)
        c = tuple((min(a) + max(a)) / 2 for a in (xs, ys, zs))
        s = tuple(max(a) - min(a) for a in (xs, ys, zs))
        visuals += (f'\n    <visual><origin xyz="{c[0]:.4f} {c[1]:.4f} {c[2]:.4f}"/><geometry>'
                    f'<box size="{s[0]:.4f} {s[1]:.4f} {s[2]:.4f}"/></geometry>'
                    '<material name="cream"/></visual>')
    urdf = f"""<?xml version="1.0"?>
<!-- ajar example (CC0) of plain URDF primitives: a cupboard of boards, a right-hinged door with
     a knob near its top corner, a drawer with a bar along its top edge. x forward, z up.
     Written by docs/examples/objects/make_fixtures.py. -->
<robot name="cupboard">
  <material name="cream"><color rgba="0.86 0.8 0.66 1"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.55 1"/></material>
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <link name="base_link"/>
  <link name="body">{visuals}
  </link>
  <joint name="fixed_body" type="fixed"><parent link="base_link"/><child link="body"/></joint>
  <link name="door">
    <inertial><mass value="2.0"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual name="door_panel"><origin xyz="0.01 -0.297 0.3"/><geometry><box size="0.02 0.594 0.6"/></geometry><material name="blue"/></visual>
    <visual name="knob"><origin xyz="0.035 -0.54 0.53" rpy="0 1.5708 0"/><geometry><cylinder radius="0.016" length="0.03"/></geometry><material name="black"/></visual>
  </link>
  <joint name="door_hinge" type="revolute">
    <origin xyz="0 0.297 0.33"/>
    <parent link="body"/><child link="door"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="5" velocity="1"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="drawer">
    <inertial><mass value="1.2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual name="drawer_front"><origin xyz="0.01 0 0"/><geometry><box size="0.02 0.594 0.28"/></geometry><material name="blue"/></visual>
    <visual name="drawer_handle"><origin xyz="0.035 0 0.115" rpy="1.5708 0 0"/><geometry><cylinder radius="0.007" length="0.4"/></geometry><material name="black"/></visual>
  </link>
  <joint name="drawer_slide" type="prismatic">
    <origin xyz="0 0 0.16"/>
    <parent link="body"/><child link="drawer"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.32" effort="5" velocity="1"/>
    <dynamics damping="1.0" friction="0.3"/>
  </joint>
</robot>
"""
    with open("cupboard.urdf", "w") as out:
        out.write(urdf)


if __name__ == "__main__":
    kitchen_cabinet()
    partnet_dresser()
    cupboard()
