"""Point-cloud surface baselines: the strokes as a point cloud, surfaced by open3d.

The evaluation compares our patches with surfaces reconstructed from the sketch's point cloud
(paper, "Comparison Against Point Cloud Surfacing"): ``stroke_point_cloud`` →
``StrokePointCloud`` (bounded, thinned evenly in space by ``grid_thinning``);
``poisson_surface`` (screened Poisson, depth 8, density-cropped), ``ball_pivoting_surface`` and
``alpha_shape_surface`` → ``BaselineSurface``.
"""
