"""Scenes: poses, shapes, objects, the workspace, geometry and the file format."""

from lgmcts.scene.geometry import (
    CLEARANCE_TOL_M,
    OVERLAP_AREA_TOL,
    arrangement_problems,
    collides_with,
    find_overlaps,
    footprint_at,
    footprint_inside,
    object_footprint_at,
    objects_outside,
    overlaps,
    support_chain,
)
from lgmcts.scene.io import SCENE_FORMAT, load_scene, save_scene, scene_from_dict, scene_json_schema, scene_to_dict
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import Box, Cylinder, Prism, Shape, bounding_radius, footprint_vertices

__all__ = [
    "Box", "CLEARANCE_TOL_M", "Cylinder", "OVERLAP_AREA_TOL", "footprint_at", "footprint_vertices", "Pose2D", "Prism", "SCENE_FORMAT", "Scene", "SceneObject", "Shape",
    "Workspace", "arrangement_problems", "bounding_radius", "collides_with", "find_overlaps", "footprint_inside",
    "load_scene", "object_footprint_at", "objects_outside", "overlaps", "save_scene", "scene_from_dict", "scene_json_schema",
    "scene_to_dict", "support_chain", "wrap_angle",
]
