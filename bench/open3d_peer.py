#!/usr/bin/python3
"""The Open3D peer of plantrec's reconstruction (the speed issue): Open3D's own pipeline on a
plantrec scan folder, as its tutorials build it — global registration (FPFH + RANSAC) and
point-to-plane ICP per pair, a pose graph (Levenberg-Marquardt, line process pruning), a
scalable TSDF — writing trajectory.log (Redwood format, camera to world) and mesh.ply into OUT,
and the time per stage as JSON on stdout. `plantrec evaluate OUT --truth SCAN/groundtruth`
then scores it as it scores plantrec.

Open3D's pinhole model has no lens distortion: each depth frame is first resampled onto the
ideal pinhole image of the same intrinsics (the Brown-Conrady model of scan.json inverted), so
that the peer sees what plantrec sees. The floor (the largest plane of each view) is removed as
plantrec removes it; nothing else is isolated (Open3D has no such step).

Usage: open3d_peer.py SCAN OUT [--ring N]  (pairs: neighbours within a ring of N views, each ring
closed, and each view with the one N frames later — plantrec's pairs on its two-ring orbits).
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import open3d as o3d

VOXEL = 0.01          # m: the features' grid (plantrec's --voxel)
MAX_DEPTH = 2.5       # m: plantrec's --max-depth
TSDF_VOXEL = 0.003    # m: plantrec's --tsdf-voxel
TRUNCATION = 0.012    # m: plantrec's --truncation
FLOOR_DISTANCE = 0.01  # m: plantrec's plane band
# The multiway tutorial's ICP reaches (15 and 1.5 of its 2 cm room-scale voxel) scaled to a plant:
# 3 and 1.5 feature voxels.
COARSE_ICP, FINE_ICP = 3 * VOXEL, 1.5 * VOXEL


def fail(message):
    print(f"open3d_peer.py: {message}", file=sys.stderr)
    sys.exit(2)


def undistorted_depth(depth_mm, k):
    """The depth image resampled onto the distortion-free pinhole image (nearest surface wins)."""
    h, w = depth_mm.shape
    k1, k2, p1, p2, k3 = (k["distortion"] + [0.0] * 5)[:5]
    v, u = np.mgrid[0:h, 0:w].astype(np.float64)
    xd, yd = (u - k["cx"]) / k["fx"], (v - k["cy"]) / k["fy"]
    x, y = xd.copy(), yd.copy()
    for _ in range(10):  # fixed-point inversion of the distortion
        r2 = x * x + y * y
        radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
        x = (xd - (2 * p1 * x * y + p2 * (r2 + 2 * x * x))) / radial
        y = (yd - (p1 * (r2 + 2 * y * y) + 2 * p2 * x * y)) / radial
    valid = depth_mm > 0
    uu = np.rint(x * k["fx"] + k["cx"]).astype(int)
    vv = np.rint(y * k["fy"] + k["cy"]).astype(int)
    inside = valid & (uu >= 0) & (uu < w) & (vv >= 0) & (vv < h)
    out = np.full((h, w), np.iinfo(np.uint16).max, dtype=np.uint16)
    np.minimum.at(out, (vv[inside], uu[inside]), depth_mm[inside])
    out[out == np.iinfo(np.uint16).max] = 0
    return out


def without_floor(depth_mm, k, scale):
    """The depth with the largest plane's pixels (the floor) and those beyond MAX_DEPTH zeroed, and its cloud."""
    h, w = depth_mm.shape
    v, u = np.mgrid[0:h, 0:w]
    z = depth_mm.astype(np.float64) / scale
    keep = (z > 0) & (z <= MAX_DEPTH)
    xyz = np.stack([(u - k["cx"]) / k["fx"] * z, (v - k["cy"]) / k["fy"] * z, z], axis=-1)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz[keep]))
    if len(cloud.points) >= 3:
        plane, _ = cloud.segment_plane(FLOOR_DISTANCE, 3, 1000)
        keep &= np.abs(xyz @ np.asarray(plane[:3]) + plane[3]) > FLOOR_DISTANCE
    out = np.where(keep, depth_mm, 0).astype(np.uint16)
    return out, o3d.geometry.PointCloud(o3d.utility.Vector3dVector(xyz[keep]))


def load_views(scan_dir, scan):
    k = scan["depth"]
    intrinsic = o3d.camera.PinholeCameraIntrinsic(k["width"], k["height"], k["fx"], k["fy"], k["cx"], k["cy"])
    views = []
    for f in scan["frames"]:
        path = os.path.join(scan_dir, f["depth"])
        raw = np.asarray(o3d.io.read_image(path))
        if raw.dtype != np.uint16 or raw.shape != (k["height"], k["width"]):
            fail(f"{path}: not a {k['width']}x{k['height']} 16-bit depth image")
        depth, cloud = without_floor(undistorted_depth(raw, k), k, k["scale"])
        views.append((o3d.geometry.Image(depth), cloud))
    return intrinsic, views


def features(cloud):
    down = cloud.voxel_down_sample(VOXEL)
    down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * VOXEL, max_nn=30))
    fpfh = o3d.pipelines.registration.compute_fpfh_feature(down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * VOXEL, max_nn=100))
    return down, fpfh


def register(source, target):
    """Open3D's global registration tutorial, then its multiway tutorial's ICP and information."""
    reg = o3d.pipelines.registration
    ransac = reg.registration_ransac_based_on_feature_matching(
        source[0], target[0], source[1], target[1], False, 1.5 * VOXEL,
        reg.TransformationEstimationPointToPoint(False), 3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(1.5 * VOXEL)],
        reg.RANSACConvergenceCriteria(100000, 0.999))
    coarse = reg.registration_icp(source[0], target[0], COARSE_ICP, ransac.transformation, reg.TransformationEstimationPointToPlane())
    fine = reg.registration_icp(source[0], target[0], FINE_ICP, coarse.transformation, reg.TransformationEstimationPointToPlane())
    info = reg.get_information_matrix_from_point_clouds(source[0], target[0], FINE_ICP, fine.transformation)
    return fine.transformation, info


def pairs_of(n, ring):
    """Odometry along the frames first (i, i + 1), then each ring closed and each view with the one a ring later."""
    out = [(i, i + 1) for i in range(n - 1)]
    for r0 in range(0, n, ring):
        last = min(r0 + ring, n) - 1
        if last - r0 >= 2:
            out.append((r0, last))
    out += [(i, i + ring) for i in range(n - ring) if ring > 1]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scan")
    ap.add_argument("out")
    ap.add_argument("--ring", type=int, default=0, help="views per ring (default: all views, one ring)")
    a = ap.parse_args()
    try:
        with open(os.path.join(a.scan, "scan.json")) as f:
            scan = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{a.scan}/scan.json: {e}")
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    times = {}
    t = time.perf_counter()
    intrinsic, views = load_views(a.scan, scan)
    n = len(views)
    times["load + preprocess"] = time.perf_counter() - t
    t = time.perf_counter()
    feats = [features(c) for _, c in views]
    times["features"] = time.perf_counter() - t
    t = time.perf_counter()
    reg = o3d.pipelines.registration
    graph = reg.PoseGraph()
    odometry = np.identity(4)
    graph.nodes.append(reg.PoseGraphNode(odometry))
    ring = a.ring if a.ring > 0 else n
    for s, tgt in pairs_of(n, ring):
        T, info = register(feats[s], feats[tgt])  # maps view s onto view tgt, as Open3D's tutorial pairs them
        neighbour = tgt == s + 1
        if neighbour:
            odometry = T @ odometry
            graph.nodes.append(reg.PoseGraphNode(np.linalg.inv(odometry)))
        graph.edges.append(reg.PoseGraphEdge(s, tgt, T, info, uncertain=not neighbour))
    times["pairs"] = time.perf_counter() - t
    t = time.perf_counter()
    reg.global_optimization(graph, reg.GlobalOptimizationLevenbergMarquardt(), reg.GlobalOptimizationConvergenceCriteria(),
                            reg.GlobalOptimizationOption(max_correspondence_distance=FINE_ICP, edge_prune_threshold=0.25,
                                                         reference_node=0))
    times["pose graph"] = time.perf_counter() - t
    t = time.perf_counter()
    volume = o3d.pipelines.integration.ScalableTSDFVolume(voxel_length=TSDF_VOXEL, sdf_trunc=TRUNCATION,
                                                          color_type=o3d.pipelines.integration.TSDFVolumeColorType.NoColor)
    for i, (depth, _) in enumerate(views):
        grey = o3d.geometry.Image(np.zeros((intrinsic.height, intrinsic.width, 3), dtype=np.uint8))
        rgbd = o3d.geometry.RGBDImage.create_from_color_and_depth(grey, depth, depth_scale=scan["depth"]["scale"],
                                                                  depth_trunc=MAX_DEPTH, convert_rgb_to_intensity=False)
        volume.integrate(rgbd, intrinsic, np.linalg.inv(graph.nodes[i].pose))
    mesh = volume.extract_triangle_mesh()
    times["tsdf + mesh"] = time.perf_counter() - t
    os.makedirs(a.out, exist_ok=True)
    o3d.io.write_triangle_mesh(os.path.join(a.out, "mesh.ply"), mesh)
    with open(os.path.join(a.out, "trajectory.log"), "w") as f:
        for i, node in enumerate(graph.nodes):
            f.write(f"{i} {i} {i + 1}\n")
            for row in node.pose:
                f.write(" ".join(f"{x:.12g}" for x in row) + "\n")
    times["total"] = sum(times.values())
    print(json.dumps({"views": n, "pairs": len(graph.edges), "seconds": times}))


if __name__ == "__main__":
    main()
