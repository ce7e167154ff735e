"""The peers' side of the comparison scripts (compare_peers.py, peer_speed.py).

BLENDER_SCRIPT runs in Blender (blender -b --python SCRIPT -- IN.obj OUT.obj): Tris to Quads with
its defaults on the whole mesh, timing the operator alone (printed as TRITOQUAD_SECONDS).
MESHLAB_SCRIPT is a meshlabserver filter script: Turn into Quad-Dominant mesh, fewest triangles;
MESHLAB_NOTHING does nothing, to time meshlabserver's reading and writing on their own.
write_mesh and write_text write the files the peers read.
"""
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter


def write_mesh(mesh, path):
    """mesh as path's extension says: .stl (Gmsh), .obj (Blender), .ply (MeshLab)."""
    writer = {"stl": vtkSTLWriter, "obj": vtkOBJWriter, "ply": vtkPLYWriter}[path[-3:]]()
    writer.SetInputData(mesh)
    writer.SetFileName(path)
    writer.Write()


def write_text(path, text):
    with open(path, "w") as f:
        f.write(text)


BLENDER_SCRIPT = r'''
import sys, time, bpy
args = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.import_scene.obj(filepath=args[0], split_mode="OFF")
obj = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = obj
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
start = time.perf_counter()
bpy.ops.mesh.tris_convert_to_quads()
seconds = time.perf_counter() - start
bpy.ops.object.mode_set(mode="OBJECT")
bpy.ops.export_scene.obj(filepath=args[1], use_selection=True, use_materials=False,
                         use_normals=False, use_uvs=False, use_triangles=False)
print("TRITOQUAD_SECONDS", seconds)
'''

MESHLAB_SCRIPT = '''<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Turn into Quad-Dominant mesh">
  <Param type="RichEnum" value="0" name="level" enum_val0="Fewest triangles" enum_val1="(in between)" enum_val2="Better quad shape" enum_cardinal="3"/>
 </filter>
</FilterScript>
'''

MESHLAB_NOTHING = '''<!DOCTYPE FilterScript>
<FilterScript>
</FilterScript>
'''
