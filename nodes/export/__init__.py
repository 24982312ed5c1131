"""The designer's exports of one reconstruction: JSON, PLY / OBJ meshes, Rhino 3DM, the HTML viewer."""
