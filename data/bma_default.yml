%YAML:1.0
---
format: facade-bma/1
working_width_px: 500
features:
   intensity_aggregation:
      levels: 6
      reduction_factor: 2.5000000000000000e-01
      statistic_scale: 8.
      scale_growth: 1.
      relative_affinity: 5.0000000000000000e-01
      min_affinity: 1.0000000000000001e-01
      min_region_px: 8.
   disparity_aggregation:
      levels: 6
      reduction_factor: 2.5000000000000000e-01
      statistic_scale: 5.0000000000000000e-01
      scale_growth: 1.
      relative_affinity: 5.0000000000000000e-01
      min_affinity: 1.0000000000000001e-01
      min_region_px: 8.
   patch_sides_px: [ 8, 16, 32 ]
   intensity_bins: 8
   disparity_bins: 8
   max_histogram_disparity_px: 64.
   gabor_orientations: 4
   gabor_wavelength_px: 8.
   gradient_sigma_px: 1.5000000000000000e+00
   color: 0
   color_bins: 4
training:
   weak_count: 100
   max_depth: 1
   weight_trim_rate: 0.
   samples_per_frame: 500
   label_consistency: 1.
   seed: 1
variant: bma+d
disparity_model:
   columns:
      - "point.x"
      - "point.y"
      - "patch.int.s8.mean"
      - "patch.int.s8.edge_h"
      - "patch.int.s8.edge_v"
      - "patch.int.s8.line_h"
      - "patch.int.s8.line_v"
      - "patch.int.s8.checker"
      - "patch.int.s16.mean"
      - "patch.int.s16.edge_h"
      - "patch.int.s16.edge_v"
      - "patch.int.s16.line_h"
      - "patch.int.s16.line_v"
      - "patch.int.s16.checker"
      - "patch.int.s32.mean"
      - "patch.int.s32.edge_h"
      - "patch.int.s32.edge_v"
      - "patch.int.s32.line_h"
      - "patch.int.s32.line_v"
      - "patch.int.s32.checker"
      - "patch.disp.s8.mean"
      - "patch.disp.s8.edge_h"
      - "patch.disp.s8.edge_v"
      - "patch.disp.s8.line_h"
      - "patch.disp.s8.line_v"
      - "patch.disp.s8.checker"
      - "patch.disp.s16.mean"
      - "patch.disp.s16.edge_h"
      - "patch.disp.s16.edge_v"
      - "patch.disp.s16.line_h"
      - "patch.disp.s16.line_v"
      - "patch.disp.s16.checker"
      - "patch.disp.s32.mean"
      - "patch.disp.s32.edge_h"
      - "patch.disp.s32.edge_v"
      - "patch.disp.s32.line_h"
      - "patch.disp.s32.line_v"
      - "patch.disp.s32.checker"
      - "pixel.disp.value"
      - "pixel.disp.grad_x"
      - "pixel.disp.grad_y"
      - "pixel.disp.grad_magnitude"
      - "pixel.disp.grad_angle"
      - "pixel.disp.laplacian"
      - "int.L1.mean"
      - "int.L1.m2"
      - "int.L1.m3"
      - "int.L1.x"
      - "int.L1.y"
      - "int.L1.x.m2"
      - "int.L1.y.m2"
      - "int.L1.elongation"
      - "int.L1.rectangularity"
      - "int.L1.pca.l1"
      - "int.L1.pca.l2"
      - "int.L1.pca.ratio"
      - "int.L1.pca.cov"
      - "int.L1.mass"
      - "int.L1.neighbours"
      - "int.L1.context.min"
      - "int.L1.context.max"
      - "int.L1.context.mean"
      - "int.L1.hist.0"
      - "int.L1.hist.1"
      - "int.L1.hist.2"
      - "int.L1.hist.3"
      - "int.L1.hist.4"
      - "int.L1.hist.5"
      - "int.L1.hist.6"
      - "int.L1.hist.7"
      - "int.L1.rel_haar.edge_h"
      - "int.L1.rel_haar.edge_v"
      - "int.L1.rel_haar.centre"
      - "int.L1.gabor.mean.0"
      - "int.L1.gabor.mean.1"
      - "int.L1.gabor.mean.2"
      - "int.L1.gabor.mean.3"
      - "int.L1.gabor.hist.0"
      - "int.L1.gabor.hist.1"
      - "int.L1.gabor.hist.2"
      - "int.L1.gabor.hist.3"
      - "int.L2.mean"
      - "int.L2.m2"
      - "int.L2.m3"
      - "int.L2.x"
      - "int.L2.y"
      - "int.L2.x.m2"
      - "int.L2.y.m2"
      - "int.L2.elongation"
      - "int.L2.rectangularity"
      - "int.L2.pca.l1"
      - "int.L2.pca.l2"
      - "int.L2.pca.ratio"
      - "int.L2.pca.cov"
      - "int.L2.mass"
      - "int.L2.neighbours"
      - "int.L2.context.min"
      - "int.L2.context.max"
      - "int.L2.context.mean"
      - "int.L2.hist.0"
      - "int.L2.hist.1"
      - "int.L2.hist.2"
      - "int.L2.hist.3"
      - "int.L2.hist.4"
      - "int.L2.hist.5"
      - "int.L2.hist.6"
      - "int.L2.hist.7"
      - "int.L2.rel_haar.edge_h"
      - "int.L2.rel_haar.edge_v"
      - "int.L2.rel_haar.centre"
      - "int.L2.gabor.mean.0"
      - "int.L2.gabor.mean.1"
      - "int.L2.gabor.mean.2"
      - "int.L2.gabor.mean.3"
      - "int.L2.gabor.hist.0"
      - "int.L2.gabor.hist.1"
      - "int.L2.gabor.hist.2"
      - "int.L2.gabor.hist.3"
      - "int.L3.mean"
      - "int.L3.m2"
      - "int.L3.m3"
      - "int.L3.x"
      - "int.L3.y"
      - "int.L3.x.m2"
      - "int.L3.y.m2"
      - "int.L3.elongation"
      - "int.L3.rectangularity"
      - "int.L3.pca.l1"
      - "int.L3.pca.l2"
      - "int.L3.pca.ratio"
      - "int.L3.pca.cov"
      - "int.L3.mass"
      - "int.L3.neighbours"
      - "int.L3.context.min"
      - "int.L3.context.max"
      - "int.L3.context.mean"
      - "int.L3.hist.0"
      - "int.L3.hist.1"
      - "int.L3.hist.2"
      - "int.L3.hist.3"
      - "int.L3.hist.4"
      - "int.L3.hist.5"
      - "int.L3.hist.6"
      - "int.L3.hist.7"
      - "int.L3.rel_haar.edge_h"
      - "int.L3.rel_haar.edge_v"
      - "int.L3.rel_haar.centre"
      - "int.L3.gabor.mean.0"
      - "int.L3.gabor.mean.1"
      - "int.L3.gabor.mean.2"
      - "int.L3.gabor.mean.3"
      - "int.L3.gabor.hist.0"
      - "int.L3.gabor.hist.1"
      - "int.L3.gabor.hist.2"
      - "int.L3.gabor.hist.3"
      - "int.L4.mean"
      - "int.L4.m2"
      - "int.L4.m3"
      - "int.L4.x"
      - "int.L4.y"
      - "int.L4.x.m2"
      - "int.L4.y.m2"
      - "int.L4.elongation"
      - "int.L4.rectangularity"
      - "int.L4.pca.l1"
      - "int.L4.pca.l2"
      - "int.L4.pca.ratio"
      - "int.L4.pca.cov"
      - "int.L4.mass"
      - "int.L4.neighbours"
      - "int.L4.context.min"
      - "int.L4.context.max"
      - "int.L4.context.mean"
      - "int.L4.hist.0"
      - "int.L4.hist.1"
      - "int.L4.hist.2"
      - "int.L4.hist.3"
      - "int.L4.hist.4"
      - "int.L4.hist.5"
      - "int.L4.hist.6"
      - "int.L4.hist.7"
      - "int.L4.rel_haar.edge_h"
      - "int.L4.rel_haar.edge_v"
      - "int.L4.rel_haar.centre"
      - "int.L4.gabor.mean.0"
      - "int.L4.gabor.mean.1"
      - "int.L4.gabor.mean.2"
      - "int.L4.gabor.mean.3"
      - "int.L4.gabor.hist.0"
      - "int.L4.gabor.hist.1"
      - "int.L4.gabor.hist.2"
      - "int.L4.gabor.hist.3"
      - "int.L5.mean"
      - "int.L5.m2"
      - "int.L5.m3"
      - "int.L5.x"
      - "int.L5.y"
      - "int.L5.x.m2"
      - "int.L5.y.m2"
      - "int.L5.elongation"
      - "int.L5.rectangularity"
      - "int.L5.pca.l1"
      - "int.L5.pca.l2"
      - "int.L5.pca.ratio"
      - "int.L5.pca.cov"
      - "int.L5.mass"
      - "int.L5.neighbours"
      - "int.L5.context.min"
      - "int.L5.context.max"
      - "int.L5.context.mean"
      - "int.L5.hist.0"
      - "int.L5.hist.1"
      - "int.L5.hist.2"
      - "int.L5.hist.3"
      - "int.L5.hist.4"
      - "int.L5.hist.5"
      - "int.L5.hist.6"
      - "int.L5.hist.7"
      - "int.L5.rel_haar.edge_h"
      - "int.L5.rel_haar.edge_v"
      - "int.L5.rel_haar.centre"
      - "int.L5.gabor.mean.0"
      - "int.L5.gabor.mean.1"
      - "int.L5.gabor.mean.2"
      - "int.L5.gabor.mean.3"
      - "int.L5.gabor.hist.0"
      - "int.L5.gabor.hist.1"
      - "int.L5.gabor.hist.2"
      - "int.L5.gabor.hist.3"
      - "int.L6.mean"
      - "int.L6.m2"
      - "int.L6.m3"
      - "int.L6.x"
      - "int.L6.y"
      - "int.L6.x.m2"
      - "int.L6.y.m2"
      - "int.L6.elongation"
      - "int.L6.rectangularity"
      - "int.L6.pca.l1"
      - "int.L6.pca.l2"
      - "int.L6.pca.ratio"
      - "int.L6.pca.cov"
      - "int.L6.mass"
      - "int.L6.neighbours"
      - "int.L6.context.min"
      - "int.L6.context.max"
      - "int.L6.context.mean"
      - "int.L6.hist.0"
      - "int.L6.hist.1"
      - "int.L6.hist.2"
      - "int.L6.hist.3"
      - "int.L6.hist.4"
      - "int.L6.hist.5"
      - "int.L6.hist.6"
      - "int.L6.hist.7"
      - "int.L6.rel_haar.edge_h"
      - "int.L6.rel_haar.edge_v"
      - "int.L6.rel_haar.centre"
      - "int.L6.gabor.mean.0"
      - "int.L6.gabor.mean.1"
      - "int.L6.gabor.mean.2"
      - "int.L6.gabor.mean.3"
      - "int.L6.gabor.hist.0"
      - "int.L6.gabor.hist.1"
      - "int.L6.gabor.hist.2"
      - "int.L6.gabor.hist.3"
      - "disp.L1.mean"
      - "disp.L1.m2"
      - "disp.L1.m3"
      - "disp.L1.x"
      - "disp.L1.y"
      - "disp.L1.x.m2"
      - "disp.L1.y.m2"
      - "disp.L1.elongation"
      - "disp.L1.rectangularity"
      - "disp.L1.pca.l1"
      - "disp.L1.pca.l2"
      - "disp.L1.pca.ratio"
      - "disp.L1.pca.cov"
      - "disp.L1.mass"
      - "disp.L1.neighbours"
      - "disp.L1.context.min"
      - "disp.L1.context.max"
      - "disp.L1.context.mean"
      - "disp.L1.hist.0"
      - "disp.L1.hist.1"
      - "disp.L1.hist.2"
      - "disp.L1.hist.3"
      - "disp.L1.hist.4"
      - "disp.L1.hist.5"
      - "disp.L1.hist.6"
      - "disp.L1.hist.7"
      - "disp.L1.rel_haar.edge_h"
      - "disp.L1.rel_haar.edge_v"
      - "disp.L1.rel_haar.centre"
      - "disp.L1.grad_x.mean"
      - "disp.L1.grad_y.mean"
      - "disp.L1.grad_x.range"
      - "disp.L1.grad_y.range"
      - "disp.L1.grad.magnitude"
      - "disp.L1.grad.angle"
      - "disp.L1.laplacian.mean"
      - "disp.L1.laplacian.abs_mean"
      - "disp.L2.mean"
      - "disp.L2.m2"
      - "disp.L2.m3"
      - "disp.L2.x"
      - "disp.L2.y"
      - "disp.L2.x.m2"
      - "disp.L2.y.m2"
      - "disp.L2.elongation"
      - "disp.L2.rectangularity"
      - "disp.L2.pca.l1"
      - "disp.L2.pca.l2"
      - "disp.L2.pca.ratio"
      - "disp.L2.pca.cov"
      - "disp.L2.mass"
      - "disp.L2.neighbours"
      - "disp.L2.context.min"
      - "disp.L2.context.max"
      - "disp.L2.context.mean"
      - "disp.L2.hist.0"
      - "disp.L2.hist.1"
      - "disp.L2.hist.2"
      - "disp.L2.hist.3"
      - "disp.L2.hist.4"
      - "disp.L2.hist.5"
      - "disp.L2.hist.6"
      - "disp.L2.hist.7"
      - "disp.L2.rel_haar.edge_h"
      - "disp.L2.rel_haar.edge_v"
      - "disp.L2.rel_haar.centre"
      - "disp.L2.grad_x.mean"
      - "disp.L2.grad_y.mean"
      - "disp.L2.grad_x.range"
      - "disp.L2.grad_y.range"
      - "disp.L2.grad.magnitude"
      - "disp.L2.grad.angle"
      - "disp.L2.laplacian.mean"
      - "disp.L2.laplacian.abs_mean"
      - "disp.L3.mean"
      - "disp.L3.m2"
      - "disp.L3.m3"
      - "disp.L3.x"
      - "disp.L3.y"
      - "disp.L3.x.m2"
      - "disp.L3.y.m2"
      - "disp.L3.elongation"
      - "disp.L3.rectangularity"
      - "disp.L3.pca.l1"
      - "disp.L3.pca.l2"
      - "disp.L3.pca.ratio"
      - "disp.L3.pca.cov"
      - "disp.L3.mass"
      - "disp.L3.neighbours"
      - "disp.L3.context.min"
      - "disp.L3.context.max"
      - "disp.L3.context.mean"
      - "disp.L3.hist.0"
      - "disp.L3.hist.1"
      - "disp.L3.hist.2"
      - "disp.L3.hist.3"
      - "disp.L3.hist.4"
      - "disp.L3.hist.5"
      - "disp.L3.hist.6"
      - "disp.L3.hist.7"
      - "disp.L3.rel_haar.edge_h"
      - "disp.L3.rel_haar.edge_v"
      - "disp.L3.rel_haar.centre"
      - "disp.L3.grad_x.mean"
      - "disp.L3.grad_y.mean"
      - "disp.L3.grad_x.range"
      - "disp.L3.grad_y.range"
      - "disp.L3.grad.magnitude"
      - "disp.L3.grad.angle"
      - "disp.L3.laplacian.mean"
      - "disp.L3.laplacian.abs_mean"
      - "disp.L4.mean"
      - "disp.L4.m2"
      - "disp.L4.m3"
      - "disp.L4.x"
      - "disp.L4.y"
      - "disp.L4.x.m2"
      - "disp.L4.y.m2"
      - "disp.L4.elongation"
      - "disp.L4.rectangularity"
      - "disp.L4.pca.l1"
      - "disp.L4.pca.l2"
      - "disp.L4.pca.ratio"
      - "disp.L4.pca.cov"
      - "disp.L4.mass"
      - "disp.L4.neighbours"
      - "disp.L4.context.min"
      - "disp.L4.context.max"
      - "disp.L4.context.mean"
      - "disp.L4.hist.0"
      - "disp.L4.hist.1"
      - "disp.L4.hist.2"
      - "disp.L4.hist.3"
      - "disp.L4.hist.4"
      - "disp.L4.hist.5"
      - "disp.L4.hist.6"
      - "disp.L4.hist.7"
      - "disp.L4.rel_haar.edge_h"
      - "disp.L4.rel_haar.edge_v"
      - "disp.L4.rel_haar.centre"
      - "disp.L4.grad_x.mean"
      - "disp.L4.grad_y.mean"
      - "disp.L4.grad_x.range"
      - "disp.L4.grad_y.range"
      - "disp.L4.grad.magnitude"
      - "disp.L4.grad.angle"
      - "disp.L4.laplacian.mean"
      - "disp.L4.laplacian.abs_mean"
      - "disp.L5.mean"
      - "disp.L5.m2"
      - "disp.L5.m3"
      - "disp.L5.x"
      - "disp.L5.y"
      - "disp.L5.x.m2"
      - "disp.L5.y.m2"
      - "disp.L5.elongation"
      - "disp.L5.rectangularity"
      - "disp.L5.pca.l1"
      - "disp.L5.pca.l2"
      - "disp.L5.pca.ratio"
      - "disp.L5.pca.cov"
      - "disp.L5.mass"
      - "disp.L5.neighbours"
      - "disp.L5.context.min"
      - "disp.L5.context.max"
      - "disp.L5.context.mean"
      - "disp.L5.hist.0"
      - "disp.L5.hist.1"
      - "disp.L5.hist.2"
      - "disp.L5.hist.3"
      - "disp.L5.hist.4"
      - "disp.L5.hist.5"
      - "disp.L5.hist.6"
      - "disp.L5.hist.7"
      - "disp.L5.rel_haar.edge_h"
      - "disp.L5.rel_haar.edge_v"
      - "disp.L5.rel_haar.centre"
      - "disp.L5.grad_x.mean"
      - "disp.L5.grad_y.mean"
      - "disp.L5.grad_x.range"
      - "disp.L5.grad_y.range"
      - "disp.L5.grad.magnitude"
      - "disp.L5.grad.angle"
      - "disp.L5.laplacian.mean"
      - "disp.L5.laplacian.abs_mean"
      - "disp.L6.mean"
      - "disp.L6.m2"
      - "disp.L6.m3"
      - "disp.L6.x"
      - "disp.L6.y"
      - "disp.L6.x.m2"
      - "disp.L6.y.m2"
      - "disp.L6.elongation"
      - "disp.L6.rectangularity"
      - "disp.L6.pca.l1"
      - "disp.L6.pca.l2"
      - "disp.L6.pca.ratio"
      - "disp.L6.pca.cov"
      - "disp.L6.mass"
      - "disp.L6.neighbours"
      - "disp.L6.context.min"
      - "disp.L6.context.max"
      - "disp.L6.context.mean"
      - "disp.L6.hist.0"
      - "disp.L6.hist.1"
      - "disp.L6.hist.2"
      - "disp.L6.hist.3"
      - "disp.L6.hist.4"
      - "disp.L6.hist.5"
      - "disp.L6.hist.6"
      - "disp.L6.hist.7"
      - "disp.L6.rel_haar.edge_h"
      - "disp.L6.rel_haar.edge_v"
      - "disp.L6.rel_haar.centre"
      - "disp.L6.grad_x.mean"
      - "disp.L6.grad_y.mean"
      - "disp.L6.grad_x.range"
      - "disp.L6.grad_y.range"
      - "disp.L6.grad.magnitude"
      - "disp.L6.grad.angle"
      - "disp.L6.laplacian.mean"
      - "disp.L6.laplacian.abs_mean"
   boost:
      format: 3
      is_classifier: 1
      var_all: 489
      var_count: 488
      ord_var_count: 488
      cat_var_count: 1
      training_params:
         boosting_type: RealAdaboost
         use_surrogates: 0
         max_categories: 10
         regression_accuracy: 9.9999997764825821e-03
         max_depth: 1
         min_sample_count: 10
         cross_validation_folds: 0
         weight_trimming_rate: 0.
      global_var_idx: 1
      var_idx: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15,
          16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31,
          32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47,
          48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63,
          64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79,
          80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95,
          96, 97, 98, 99, 100, 101, 102, 103, 104, 105, 106, 107, 108,
          109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119, 120,
          121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132,
          133, 134, 135, 136, 137, 138, 139, 140, 141, 142, 143, 144,
          145, 146, 147, 148, 149, 150, 151, 152, 153, 154, 155, 156,
          157, 158, 159, 160, 161, 162, 163, 164, 165, 166, 167, 168,
          169, 170, 171, 172, 173, 174, 175, 176, 177, 178, 179, 180,
          181, 182, 183, 184, 185, 186, 187, 188, 189, 190, 191, 192,
          193, 194, 195, 196, 197, 198, 199, 200, 201, 202, 203, 204,
          205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216,
          217, 218, 219, 220, 221, 222, 223, 224, 225, 226, 227, 228,
          229, 230, 231, 232, 233, 234, 235, 236, 237, 238, 239, 240,
          241, 242, 243, 244, 245, 246, 247, 248, 249, 250, 251, 252,
          253, 254, 255, 256, 257, 258, 259, 260, 261, 262, 263, 264,
          265, 266, 267, 268, 269, 270, 271, 272, 273, 274, 275, 276,
          277, 278, 279, 280, 281, 282, 283, 284, 285, 286, 287, 288,
          289, 290, 291, 292, 293, 294, 295, 296, 297, 298, 299, 300,
          301, 302, 303, 304, 305, 306, 307, 308, 309, 310, 311, 312,
          313, 314, 315, 316, 317, 318, 319, 320, 321, 322, 323, 324,
          325, 326, 327, 328, 329, 330, 331, 332, 333, 334, 335, 336,
          337, 338, 339, 340, 341, 342, 343, 344, 345, 346, 347, 348,
          349, 350, 351, 352, 353, 354, 355, 356, 357, 358, 359, 360,
          361, 362, 363, 364, 365, 366, 367, 368, 369, 370, 371, 372,
          373, 374, 375, 376, 377, 378, 379, 380, 381, 382, 383, 384,
          385, 386, 387, 388, 389, 390, 391, 392, 393, 394, 395, 396,
          397, 398, 399, 400, 401, 402, 403, 404, 405, 406, 407, 408,
          409, 410, 411, 412, 413, 414, 415, 416, 417, 418, 419, 420,
          421, 422, 423, 424, 425, 426, 427, 428, 429, 430, 431, 432,
          433, 434, 435, 436, 437, 438, 439, 440, 441, 442, 443, 444,
          445, 446, 447, 448, 449, 450, 451, 452, 453, 454, 455, 456,
          457, 458, 459, 460, 461, 462, 463, 464, 465, 466, 467, 468,
          469, 470, 471, 472, 473, 474, 475, 476, 477, 478, 479, 480,
          481, 482, 483, 484, 485, 486, 487 ]
      var_type: [ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 1 ]
      cat_ofs: [ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 ]
      class_labels: [ 0, 1 ]
      missing_subst: [ 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0. ]
      ntrees: 100
      trees:
         -
            nodes:
               -
                  depth: 0
                  value: 1.0872641782039411e-01
                  splits:
                     - { var:458, quality:7.7051842212677002e-01,
                         le:9.3663990497589111e-01 }
               -
                  depth: 1
                  value: -1.7708276201512061e+00
               -
                  depth: 1
                  value: 1.1867968678014471e+00
         -
            nodes:
               -
                  depth: 0
                  value: -1.6547421429349914e-08
                  splits:
                     - { var:455, quality:3.6207231879234314e-01,
                         le:4.9755790829658508e-01 }
               -
                  depth: 1
                  value: 5.5023514965574882e-01
               -
                  depth: 1
                  value: -9.1419025474904503e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.4949505271597416e-09
                  splits:
                     - { var:479, quality:2.7460238337516785e-01,
                         le:1.1456398293375969e-02 }
               -
                  depth: 1
                  value: 6.0540821393440236e-01
               -
                  depth: 1
                  value: -5.5961165709761929e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.1612783761851304e-08
                  splits:
                     - { var:230, quality:2.4307575821876526e-01,
                         le:7.5226678848266602e+00 }
               -
                  depth: 1
                  value: 7.5091758118469076e-01
               -
                  depth: 1
                  value: -4.0284113762922724e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.7864437720833592e-08
                  splits:
                     - { var:468, quality:2.6576539874076843e-01,
                         le:5.6502091884613037e-01 }
               -
                  depth: 1
                  value: 4.0167501981497705e-01
               -
                  depth: 1
                  value: -8.6114991601162028e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.4436808126605848e-10
                  splits:
                     - { var:247, quality:1.7567256093025208e-01,
                         le:3.0944501049816608e-03 }
               -
                  depth: 1
                  value: 2.5762316340493857e-01
               -
                  depth: 1
                  value: -8.6128053839062158e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.7472943844327774e-09
                  splits:
                     - { var:419, quality:1.4190636575222015e-01,
                         le:1.2334372149780393e-04 }
               -
                  depth: 1
                  value: 3.7949574580802975e-01
               -
                  depth: 1
                  value: -4.1382419244057217e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.9776481882956392e-09
                  splits:
                     - { var:377, quality:1.3219144940376282e-01,
                         le:4.9989271163940430e+00 }
               -
                  depth: 1
                  value: 8.3045191733623314e-01
               -
                  depth: 1
                  value: -1.9669184899235467e-01
         -
            nodes:
               -
                  depth: 0
                  value: 7.6411622000997389e-09
                  splits:
                     - { var:36, quality:1.5829896926879883e-01,
                         le:7.5920950621366501e-03 }
               -
                  depth: 1
                  value: 3.4323987166500775e-01
               -
                  depth: 1
                  value: -5.2189511269511413e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.0237767058717867e-09
                  splits:
                     - { var:458, quality:1.4760376513004303e-01,
                         le:2.2959949970245361e+00 }
               -
                  depth: 1
                  value: -2.8984699867222913e-01
               -
                  depth: 1
                  value: 5.8105084148410735e-01
         -
            nodes:
               -
                  depth: 0
                  value: 9.4276786288752810e-10
                  splits:
                     - { var:21, quality:1.0369829833507538e-01,
                         le:-1.8652343750000000e-01 }
               -
                  depth: 1
                  value: -1.3640980288228093e+00
               -
                  depth: 1
                  value: 1.1875130734525745e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.2637093017490976e-10
                  splits:
                     - { var:458, quality:1.2016722559928894e-01,
                         le:9.2956352233886719e-01 }
               -
                  depth: 1
                  value: 8.5807380579735326e-01
               -
                  depth: 1
                  value: -1.7458939855765634e-01
         -
            nodes:
               -
                  depth: 0
                  value: -6.3777871169155400e-09
                  splits:
                     - { var:467, quality:9.8734855651855469e-02,
                         le:2.9626841545104980e+00 }
               -
                  depth: 1
                  value: -2.6309497988419861e-01
               -
                  depth: 1
                  value: 4.0462738380102414e-01
         -
            nodes:
               -
                  depth: 0
                  value: 7.4571331886286320e-09
                  splits:
                     - { var:35, quality:1.0540294647216797e-01,
                         le:1.1430932208895683e-02 }
               -
                  depth: 1
                  value: 2.1613122042658003e-01
               -
                  depth: 1
                  value: -5.4299328176402650e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5338101209169991e-09
                  splits:
                     - { var:233, quality:9.0005934238433838e-02,
                         le:6.0610574483871460e-01 }
               -
                  depth: 1
                  value: 1.8895087852120881e-01
               -
                  depth: 1
                  value: -5.2558778284038765e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.5671419692918535e-09
                  splits:
                     - { var:261, quality:1.0045675188302994e-01,
                         le:6.7551757812500000e+01 }
               -
                  depth: 1
                  value: 2.9142475331011292e-01
               -
                  depth: 1
                  value: -3.7048147456702196e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.6791802318602216e-09
                  splits:
                     - { var:118, quality:9.5319040119647980e-02,
                         le:1.0083182525634766e+02 }
               -
                  depth: 1
                  value: -1.5168547826362841e-01
               -
                  depth: 1
                  value: 7.4675892811064315e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.1788599076397863e-09
                  splits:
                     - { var:456, quality:8.2026086747646332e-02,
                         le:2.3298119194805622e-03 }
               -
                  depth: 1
                  value: 8.9301369278417336e-02
               -
                  depth: 1
                  value: -1.5953885406751060e+00
         -
            nodes:
               -
                  depth: 0
                  value: -1.1041829685012058e-09
                  splits:
                     - { var:243, quality:7.9477451741695404e-02,
                         le:2.1500000000000000e+01 }
               -
                  depth: 1
                  value: -1.6398047082855316e-01
               -
                  depth: 1
                  value: 5.3476207023984934e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.5648551813760757e-09
                  splits:
                     - { var:32, quality:7.6435856521129608e-02,
                         le:6.3511047363281250e+00 }
               -
                  depth: 1
                  value: 3.2685148276600751e-01
               -
                  depth: 1
                  value: -2.4702918897156567e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.9838663637942176e-09
                  splits:
                     - { var:480, quality:6.1963070183992386e-02,
                         le:1.3420538976788521e-02 }
               -
                  depth: 1
                  value: 1.9814702793223529e-01
               -
                  depth: 1
                  value: -3.2807998776389674e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5404381523271230e-09
                  splits:
                     - { var:446, quality:6.5706260502338409e-02,
                         le:1.6057237386703491e+00 }
               -
                  depth: 1
                  value: -1.2250225526290773e-01
               -
                  depth: 1
                  value: 6.0281289489627021e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.5809804626292024e-10
                  splits:
                     - { var:442, quality:8.6341112852096558e-02,
                         le:1.3773143291473389e-02 }
               -
                  depth: 1
                  value: 3.2406714107844292e-01
               -
                  depth: 1
                  value: -2.8301348693298467e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.0532832372964055e-09
                  splits:
                     - { var:455, quality:5.9690706431865692e-02,
                         le:4.0879595279693604e-01 }
               -
                  depth: 1
                  value: 2.7611625979498511e-01
               -
                  depth: 1
                  value: -2.2538622882147674e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.3488244658233786e-09
                  splits:
                     - { var:119, quality:7.1665666997432709e-02,
                         le:5.2763633728027344e+00 }
               -
                  depth: 1
                  value: 2.4170563955079893e-01
               -
                  depth: 1
                  value: -3.1199552590165314e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5269480544948477e-09
                  splits:
                     - { var:2, quality:6.2907360494136810e-02,
                         le:5.5398437500000000e+01 }
               -
                  depth: 1
                  value: -3.0211615765336020e-01
               -
                  depth: 1
                  value: 2.1790390046503971e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.0757166257288256e-09
                  splits:
                     - { var:265, quality:5.7807214558124542e-02,
                         le:1.4767047762870789e-01 }
               -
                  depth: 1
                  value: 3.0009939664233853e-01
               -
                  depth: 1
                  value: -2.0104052367225439e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.8514809268099737e-09
                  splits:
                     - { var:232, quality:6.4039856195449829e-02,
                         le:7.2683584690093994e-01 }
               -
                  depth: 1
                  value: -1.6754845931681087e-01
               -
                  depth: 1
                  value: 4.0684066773054345e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.6573746291761217e-09
                  splits:
                     - { var:196, quality:6.7011892795562744e-02,
                         le:5.0078451633453369e-01 }
               -
                  depth: 1
                  value: 2.7021730265793703e-01
               -
                  depth: 1
                  value: -2.5968337141832237e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.1432950129093821e-09
                  splits:
                     - { var:186, quality:6.3353605568408966e-02,
                         le:1.6025779724121094e+01 }
               -
                  depth: 1
                  value: 1.1998865158409540e+00
               -
                  depth: 1
                  value: -7.6145010517922329e-02
         -
            nodes:
               -
                  depth: 0
                  value: -4.3444479869152381e-09
                  splits:
                     - { var:208, quality:7.3502242565155029e-02,
                         le:1.8662338256835938e+01 }
               -
                  depth: 1
                  value: -4.1691370293982261e-01
               -
                  depth: 1
                  value: 1.8860404787589344e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.0417663676699577e-10
                  splits:
                     - { var:238, quality:7.1011826395988464e-02,
                         le:1.9442641641944647e-03 }
               -
                  depth: 1
                  value: 2.2393133616422697e-01
               -
                  depth: 1
                  value: -3.3432013186172388e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.2815978536522652e-09
                  splits:
                     - { var:259, quality:6.0406673699617386e-02,
                         le:9.4646469116210938e+01 }
               -
                  depth: 1
                  value: 1.4612130372421284e-01
               -
                  depth: 1
                  value: -4.4325505297700396e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.5516255775611051e-11
                  splits:
                     - { var:27, quality:5.7824991643428802e-02,
                         le:3.7923179566860199e-02 }
               -
                  depth: 1
                  value: 9.5399026223622910e-02
               -
                  depth: 1
                  value: -7.0570404871387116e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.6615533317559027e-09
                  splits:
                     - { var:33, quality:7.1587339043617249e-02,
                         le:2.2305576130747795e-03 }
               -
                  depth: 1
                  value: -2.1509075159212604e-01
               -
                  depth: 1
                  value: 3.5176591963415821e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.1128193797711853e-09
                  splits:
                     - { var:220, quality:5.1187448203563690e-02,
                         le:-1.4978311061859131e+00 }
               -
                  depth: 1
                  value: 3.2049540744676586e-01
               -
                  depth: 1
                  value: -1.6667126378499886e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.8814261224649617e-09
                  splits:
                     - { var:459, quality:4.7266077250242233e-02,
                         le:7.5980454683303833e-01 }
               -
                  depth: 1
                  value: 7.5388817292727631e-02
               -
                  depth: 1
                  value: -7.3835682039580730e-01
         -
            nodes:
               -
                  depth: 0
                  value: -8.3339596404562895e-10
                  splits:
                     - { var:465, quality:5.4246310144662857e-02,
                         le:4.0500000000000000e+01 }
               -
                  depth: 1
                  value: -9.5604873570937637e-02
               -
                  depth: 1
                  value: 6.4623327313175405e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.0661343704319119e-09
                  splits:
                     - { var:456, quality:5.3574286401271820e-02,
                         le:2.0113904611207545e-04 }
               -
                  depth: 1
                  value: 1.8585487280364033e-01
               -
                  depth: 1
                  value: -3.0028140662068975e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.0896296536763150e-09
                  splits:
                     - { var:466, quality:6.0075256973505020e-02,
                         le:5.3536064922809601e-02 }
               -
                  depth: 1
                  value: 2.7027624613023704e-01
               -
                  depth: 1
                  value: -2.3171981854436571e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.2567795350009505e-10
                  splits:
                     - { var:194, quality:4.9217853695154190e-02,
                         le:1.7845640182495117e+00 }
               -
                  depth: 1
                  value: 1.8140208071371086e-01
               -
                  depth: 1
                  value: -2.8149557016808840e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.5856576170229000e-09
                  splits:
                     - { var:162, quality:5.9396963566541672e-02,
                         le:6.2910056114196777e-01 }
               -
                  depth: 1
                  value: 5.0289467643733921e-01
               -
                  depth: 1
                  value: -1.2860741679507667e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.9841235047479602e-10
                  splits:
                     - { var:392, quality:5.7496365159749985e-02,
                         le:1.9824060797691345e-01 }
               -
                  depth: 1
                  value: 6.8640412241450663e-02
               -
                  depth: 1
                  value: -1.2176549245193244e+00
         -
            nodes:
               -
                  depth: 0
                  value: 2.0923471800235163e-09
                  splits:
                     - { var:461, quality:5.1771439611911774e-02,
                         le:5.8753392659127712e-04 }
               -
                  depth: 1
                  value: 7.8369858542075552e-02
               -
                  depth: 1
                  value: -7.9628702523117179e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.0040615251823120e-10
                  splits:
                     - { var:455, quality:4.9573790282011032e-02,
                         le:5.3605985641479492e-01 }
               -
                  depth: 1
                  value: 2.0893844965044805e-01
               -
                  depth: 1
                  value: -2.4552516850856404e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.5566360472101454e-10
                  splits:
                     - { var:224, quality:5.0330765545368195e-02,
                         le:5.3337261199951172e+01 }
               -
                  depth: 1
                  value: 2.4460807537466528e-01
               -
                  depth: 1
                  value: -2.1301270012694556e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.1355863789684235e-09
                  splits:
                     - { var:487, quality:5.6592024862766266e-02,
                         le:4.6859878301620483e-01 }
               -
                  depth: 1
                  value: -2.4497619035177590e-01
               -
                  depth: 1
                  value: 2.4012429881420094e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.0776538503579801e-10
                  splits:
                     - { var:30, quality:5.4795246571302414e-02,
                         le:1.3419596478343010e-02 }
               -
                  depth: 1
                  value: 1.5275388017103875e-01
               -
                  depth: 1
                  value: -3.7861221506736509e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.4288724332145392e-09
                  splits:
                     - { var:14, quality:4.4260747730731964e-02,
                         le:8.9016189575195312e+01 }
               -
                  depth: 1
                  value: -1.2599284914218201e-01
               -
                  depth: 1
                  value: 3.6904099115573519e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.2861607378837514e-10
                  splits:
                     - { var:35, quality:4.3335426598787308e-02,
                         le:4.7116335481405258e-03 }
               -
                  depth: 1
                  value: 1.8518975273975274e-01
               -
                  depth: 1
                  value: -2.4124835367638051e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.0727648213107465e-10
                  splits:
                     - { var:299, quality:5.5916424840688705e-02,
                         le:8.7324306368827820e-02 }
               -
                  depth: 1
                  value: 1.1625283718226659e-01
               -
                  depth: 1
                  value: -5.2709143148320659e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.3406498132063736e-10
                  splits:
                     - { var:409, quality:5.1789131015539169e-02,
                         le:1.5084358453750610e+00 }
               -
                  depth: 1
                  value: -8.5314019915466027e-02
               -
                  depth: 1
                  value: 7.0655711470077931e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.5084256830926083e-09
                  splits:
                     - { var:60, quality:4.7129273414611816e-02,
                         le:1.5791666030883789e+01 }
               -
                  depth: 1
                  value: -1.0467803819605254e-01
               -
                  depth: 1
                  value: 4.8705265805125020e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.3201726396181722e-09
                  splits:
                     - { var:461, quality:4.4063087552785873e-02,
                         le:2.8550223214551806e-04 }
               -
                  depth: 1
                  value: 1.3265889055114491e-01
               -
                  depth: 1
                  value: -3.4743575040766878e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.6884581155625866e-09
                  splits:
                     - { var:451, quality:4.6960227191448212e-02,
                         le:4.8206019401550293e+00 }
               -
                  depth: 1
                  value: 5.2702365208602353e-01
               -
                  depth: 1
                  value: -9.7513390269407238e-02
         -
            nodes:
               -
                  depth: 0
                  value: -1.2013192677294728e-09
                  splits:
                     - { var:264, quality:4.3659012764692307e-02,
                         le:1.4709550142288208e-01 }
               -
                  depth: 1
                  value: -4.3370058786031968e-01
               -
                  depth: 1
                  value: 1.0731016661707972e-01
         -
            nodes:
               -
                  depth: 0
                  value: -8.0245626874476228e-10
                  splits:
                     - { var:421, quality:4.6161595731973648e-02,
                         le:5.1482129096984863e-01 }
               -
                  depth: 1
                  value: -1.4035376692507355e+00
               -
                  depth: 1
                  value: 5.2141626801701306e-02
         -
            nodes:
               -
                  depth: 0
                  value: 3.1622371378096126e-10
                  splits:
                     - { var:417, quality:4.0769733488559723e-02,
                         le:9.5352357625961304e-01 }
               -
                  depth: 1
                  value: -5.5525202038206323e-02
               -
                  depth: 1
                  value: 9.3953993361470789e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.4352483625408008e-09
                  splits:
                     - { var:486, quality:4.0762171149253845e-02,
                         le:-7.2324313223361969e-03 }
               -
                  depth: 1
                  value: -1.2716074186759488e-01
               -
                  depth: 1
                  value: 3.3419170143493665e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.5317287461883020e-09
                  splits:
                     - { var:37, quality:4.5441608875989914e-02,
                         le:1.3081577420234680e-01 }
               -
                  depth: 1
                  value: -8.4394999688415559e-02
               -
                  depth: 1
                  value: 6.0375665262925116e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.3205215580748452e-09
                  splits:
                     - { var:243, quality:4.4609136879444122e-02,
                         le:3.2500000000000000e+01 }
               -
                  depth: 1
                  value: -7.2225464038301823e-02
               -
                  depth: 1
                  value: 7.2291368206742257e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.1031274455473980e-09
                  splits:
                     - { var:234, quality:5.1083736121654510e-02,
                         le:1.4412846649065614e-03 }
               -
                  depth: 1
                  value: 1.0381493148539643e-01
               -
                  depth: 1
                  value: -5.4111548579814228e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.0738628080095996e-09
                  splits:
                     - { var:60, quality:4.1880734264850616e-02,
                         le:3.9166665077209473e+00 }
               -
                  depth: 1
                  value: 2.5461308110200642e-01
               -
                  depth: 1
                  value: -1.6963559068636400e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.6817750181653009e-09
                  splits:
                     - { var:465, quality:3.8266461342573166e-02,
                         le:4.3500000000000000e+01 }
               -
                  depth: 1
                  value: -6.7962866730154087e-02
               -
                  depth: 1
                  value: 6.3855683922346662e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.0828868252001770e-09
                  splits:
                     - { var:88, quality:3.6446034908294678e-02,
                         le:6.9047617912292480e-01 }
               -
                  depth: 1
                  value: 3.9810146263625890e-01
               -
                  depth: 1
                  value: -9.6635361216994231e-02
         -
            nodes:
               -
                  depth: 0
                  value: 4.8554313667074466e-09
                  splits:
                     - { var:109, quality:3.1236687675118446e-02,
                         le:1.8238095045089722e+00 }
               -
                  depth: 1
                  value: 5.7692547796566573e-02
               -
                  depth: 1
                  value: -6.0703173827391088e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.2824116650236763e-09
                  splits:
                     - { var:229, quality:3.6370728164911270e-02,
                         le:5.5716850280761719e+01 }
               -
                  depth: 1
                  value: -2.1175382936529380e-01
               -
                  depth: 1
                  value: 1.7611764637134514e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.8823735867906108e-09
                  splits:
                     - { var:233, quality:4.2320553213357925e-02,
                         le:4.9896273016929626e-01 }
               -
                  depth: 1
                  value: 2.2726551081994600e-01
               -
                  depth: 1
                  value: -1.9172656204046912e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5566212071084172e-09
                  splits:
                     - { var:259, quality:4.4093511998653412e-02,
                         le:5.4935623168945312e+01 }
               -
                  depth: 1
                  value: 2.1042435034446846e-01
               -
                  depth: 1
                  value: -2.1592361735636595e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.2419931078974850e-09
                  splits:
                     - { var:134, quality:4.5199126005172729e-02,
                         le:2.3145519256591797e+01 }
               -
                  depth: 1
                  value: -1.4303234069174497e-01
               -
                  depth: 1
                  value: 3.2959673287254970e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.4869910513524554e-09
                  splits:
                     - { var:218, quality:3.8977306336164474e-02,
                         le:-2.1638175845146179e-01 }
               -
                  depth: 1
                  value: 2.6669960724091663e-01
               -
                  depth: 1
                  value: -1.5072675712679642e-01
         -
            nodes:
               -
                  depth: 0
                  value: -6.0108344774247077e-09
                  splits:
                     - { var:33, quality:4.3109353631734848e-02,
                         le:5.7373046875000000e-02 }
               -
                  depth: 1
                  value: 9.6190954441117360e-02
               -
                  depth: 1
                  value: -4.8413075481118967e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.0661699302332144e-10
                  splits:
                     - { var:453, quality:3.7774965167045593e-02,
                         le:1.9537947082426399e-06 }
               -
                  depth: 1
                  value: -1.5149588427553232e-01
               -
                  depth: 1
                  value: 2.5674781001295122e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.1252901615604623e-09
                  splits:
                     - { var:406, quality:3.3065605908632278e-02,
                         le:5.9605407714843750e-01 }
               -
                  depth: 1
                  value: 3.9173491976845852e-02
               -
                  depth: 1
                  value: -1.2367040190578911e+00
         -
            nodes:
               -
                  depth: 0
                  value: 2.5719426588400226e-12
                  splits:
                     - { var:223, quality:3.8746122270822525e-02,
                         le:3.5539588928222656e+01 }
               -
                  depth: 1
                  value: 5.3578750585286283e-01
               -
                  depth: 1
                  value: -7.9272833581926966e-02
         -
            nodes:
               -
                  depth: 0
                  value: 4.1356740237523967e-10
                  splits:
                     - { var:258, quality:3.5738285630941391e-02,
                         le:2.1084671020507812e+02 }
               -
                  depth: 1
                  value: -9.3400596084747586e-02
               -
                  depth: 1
                  value: 4.0444570867718566e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.3757968079176642e-09
                  splits:
                     - { var:264, quality:3.9356671273708344e-02,
                         le:2.3115655779838562e-01 }
               -
                  depth: 1
                  value: -2.7387783306422686e-01
               -
                  depth: 1
                  value: 1.4835559295727169e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.7088097574390006e-09
                  splits:
                     - { var:456, quality:3.4562233835458755e-02,
                         le:1.0809539526235312e-04 }
               -
                  depth: 1
                  value: 2.0992226146371309e-01
               -
                  depth: 1
                  value: -1.6863495367347503e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.8614090234504959e-09
                  splits:
                     - { var:455, quality:3.7905167788267136e-02,
                         le:3.3991608023643494e-01 }
               -
                  depth: 1
                  value: 3.2266284426700242e-01
               -
                  depth: 1
                  value: -1.2212852071503009e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.0893645310599938e-09
                  splits:
                     - { var:127, quality:3.5170674324035645e-02,
                         le:1.0647594172041863e-04 }
               -
                  depth: 1
                  value: 1.6401142246433426e-01
               -
                  depth: 1
                  value: -2.1983390690551924e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.6085838631360450e-09
                  splits:
                     - { var:36, quality:3.7615023553371429e-02,
                         le:3.9482964202761650e-03 }
               -
                  depth: 1
                  value: 2.0008738778410998e-01
               -
                  depth: 1
                  value: -1.9285082790819363e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.2900721266830147e-09
                  splits:
                     - { var:441, quality:2.9361369088292122e-02,
                         le:3.6887198686599731e-02 }
               -
                  depth: 1
                  value: -1.1019533282308655e-01
               -
                  depth: 1
                  value: 2.7419720909343392e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.4388684036748925e-09
                  splits:
                     - { var:404, quality:4.1796468198299408e-02,
                         le:-3.2943934202194214e-02 }
               -
                  depth: 1
                  value: 2.4476424564946667e-01
               -
                  depth: 1
                  value: -1.7595227635583158e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.9793729438590020e-10
                  splits:
                     - { var:111, quality:3.1994409859180450e-02,
                         le:1.0007544708251953e+02 }
               -
                  depth: 1
                  value: 9.7413103338973892e-02
               -
                  depth: 1
                  value: -3.4224341934223917e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.3571564674893831e-09
                  splits:
                     - { var:32, quality:3.4452740103006363e-02,
                         le:4.9011230468750000e+00 }
               -
                  depth: 1
                  value: 3.7011676779931046e-01
               -
                  depth: 1
                  value: -9.7607127413803105e-02
         -
            nodes:
               -
                  depth: 0
                  value: 2.1541124435109891e-10
                  splits:
                     - { var:357, quality:3.7354499101638794e-02,
                         le:8.0633640289306641e-02 }
               -
                  depth: 1
                  value: 3.5396268860406360e-01
               -
                  depth: 1
                  value: -1.1034902585407014e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.3983506234548166e-09
                  splits:
                     - { var:258, quality:3.2229486852884293e-02,
                         le:2.8089437484741211e+01 }
               -
                  depth: 1
                  value: -3.3517259506478364e-01
               -
                  depth: 1
                  value: 1.0006466639455426e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.8311023457799762e-10
                  splits:
                     - { var:460, quality:3.6312155425548553e-02,
                         le:1.8304623663425446e-03 }
               -
                  depth: 1
                  value: 1.9518409620216087e-01
               -
                  depth: 1
                  value: -1.9067474374446611e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.6066528227479853e-09
                  splits:
                     - { var:457, quality:4.0020212531089783e-02,
                         le:5.1434077322483063e-03 }
               -
                  depth: 1
                  value: -1.2935509782011939e-01
               -
                  depth: 1
                  value: 3.2176976283192549e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.9226533117431777e-10
                  splits:
                     - { var:405, quality:3.0689695850014687e-02,
                         le:8.6286272853612900e-03 }
               -
                  depth: 1
                  value: 1.8568554775651075e-01
               -
                  depth: 1
                  value: -1.6875694235117486e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.6090423852419056e-09
                  splits:
                     - { var:247, quality:3.8666348904371262e-02,
                         le:5.0410270690917969e-02 }
               -
                  depth: 1
                  value: 1.0902454630703388e-01
               -
                  depth: 1
                  value: -3.7236816546759044e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.4767861156742997e-09
                  splits:
                     - { var:3, quality:3.4914854913949966e-02,
                         le:4.5937499403953552e-01 }
               -
                  depth: 1
                  value: 1.6417619465510030e-01
               -
                  depth: 1
                  value: -2.1796149829465256e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.2107426951277058e-09
                  splits:
                     - { var:430, quality:3.3305700868368149e-02,
                         le:3.6918454170227051e+00 }
               -
                  depth: 1
                  value: -1.2989403979770114e-01
               -
                  depth: 1
                  value: 2.6380084457393937e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.3978591348424395e-09
                  splits:
                     - { var:431, quality:5.0784129649400711e-02,
                         le:7.9623913764953613e-01 }
               -
                  depth: 1
                  value: 1.2174361584296715e-01
               -
                  depth: 1
                  value: -4.4671963311374246e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.7682525426146984e-11
                  splits:
                     - { var:430, quality:2.9161067679524422e-02,
                         le:5.6018915176391602e+00 }
               -
                  depth: 1
                  value: -9.6231437336892156e-02
               -
                  depth: 1
                  value: 3.1388291675726537e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.8311733185793187e-10
                  splits:
                     - { var:35, quality:3.1831562519073486e-02,
                         le:4.2879874818027020e-03 }
               -
                  depth: 1
                  value: 1.4802787358171424e-01
               -
                  depth: 1
                  value: -2.2009225311065506e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.4080744776711788e-09
                  splits:
                     - { var:455, quality:2.9891554266214371e-02,
                         le:5.3400361537933350e-01 }
               -
                  depth: 1
                  value: 1.6935622326011776e-01
               -
                  depth: 1
                  value: -1.8010784858549833e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.7251874164961091e-09
                  splits:
                     - { var:224, quality:3.7612572312355042e-02,
                         le:5.7359352111816406e+01 }
               -
                  depth: 1
                  value: 1.8774771880942734e-01
               -
                  depth: 1
                  value: -2.0553005778663319e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.1583593418539427e-09
                  splits:
                     - { var:260, quality:2.9286988079547882e-02,
                         le:1.0293212890625000e+02 }
               -
                  depth: 1
                  value: -1.6153686825038052e-01
               -
                  depth: 1
                  value: 1.8495703208127426e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.3738747987559772e-09
                  splits:
                     - { var:232, quality:2.8916947543621063e-02,
                         le:7.2683584690093994e-01 }
               -
                  depth: 1
                  value: -1.0297047787284083e-01
               -
                  depth: 1
                  value: 2.8965731886884588e-01
image_model:
   columns:
      - "point.x"
      - "point.y"
      - "patch.int.s8.mean"
      - "patch.int.s8.edge_h"
      - "patch.int.s8.edge_v"
      - "patch.int.s8.line_h"
      - "patch.int.s8.line_v"
      - "patch.int.s8.checker"
      - "patch.int.s16.mean"
      - "patch.int.s16.edge_h"
      - "patch.int.s16.edge_v"
      - "patch.int.s16.line_h"
      - "patch.int.s16.line_v"
      - "patch.int.s16.checker"
      - "patch.int.s32.mean"
      - "patch.int.s32.edge_h"
      - "patch.int.s32.edge_v"
      - "patch.int.s32.line_h"
      - "patch.int.s32.line_v"
      - "patch.int.s32.checker"
      - "int.L1.mean"
      - "int.L1.m2"
      - "int.L1.m3"
      - "int.L1.x"
      - "int.L1.y"
      - "int.L1.x.m2"
      - "int.L1.y.m2"
      - "int.L1.elongation"
      - "int.L1.rectangularity"
      - "int.L1.pca.l1"
      - "int.L1.pca.l2"
      - "int.L1.pca.ratio"
      - "int.L1.pca.cov"
      - "int.L1.mass"
      - "int.L1.neighbours"
      - "int.L1.context.min"
      - "int.L1.context.max"
      - "int.L1.context.mean"
      - "int.L1.hist.0"
      - "int.L1.hist.1"
      - "int.L1.hist.2"
      - "int.L1.hist.3"
      - "int.L1.hist.4"
      - "int.L1.hist.5"
      - "int.L1.hist.6"
      - "int.L1.hist.7"
      - "int.L1.rel_haar.edge_h"
      - "int.L1.rel_haar.edge_v"
      - "int.L1.rel_haar.centre"
      - "int.L1.gabor.mean.0"
      - "int.L1.gabor.mean.1"
      - "int.L1.gabor.mean.2"
      - "int.L1.gabor.mean.3"
      - "int.L1.gabor.hist.0"
      - "int.L1.gabor.hist.1"
      - "int.L1.gabor.hist.2"
      - "int.L1.gabor.hist.3"
      - "int.L2.mean"
      - "int.L2.m2"
      - "int.L2.m3"
      - "int.L2.x"
      - "int.L2.y"
      - "int.L2.x.m2"
      - "int.L2.y.m2"
      - "int.L2.elongation"
      - "int.L2.rectangularity"
      - "int.L2.pca.l1"
      - "int.L2.pca.l2"
      - "int.L2.pca.ratio"
      - "int.L2.pca.cov"
      - "int.L2.mass"
      - "int.L2.neighbours"
      - "int.L2.context.min"
      - "int.L2.context.max"
      - "int.L2.context.mean"
      - "int.L2.hist.0"
      - "int.L2.hist.1"
      - "int.L2.hist.2"
      - "int.L2.hist.3"
      - "int.L2.hist.4"
      - "int.L2.hist.5"
      - "int.L2.hist.6"
      - "int.L2.hist.7"
      - "int.L2.rel_haar.edge_h"
      - "int.L2.rel_haar.edge_v"
      - "int.L2.rel_haar.centre"
      - "int.L2.gabor.mean.0"
      - "int.L2.gabor.mean.1"
      - "int.L2.gabor.mean.2"
      - "int.L2.gabor.mean.3"
      - "int.L2.gabor.hist.0"
      - "int.L2.gabor.hist.1"
      - "int.L2.gabor.hist.2"
      - "int.L2.gabor.hist.3"
      - "int.L3.mean"
      - "int.L3.m2"
      - "int.L3.m3"
      - "int.L3.x"
      - "int.L3.y"
      - "int.L3.x.m2"
      - "int.L3.y.m2"
      - "int.L3.elongation"
      - "int.L3.rectangularity"
      - "int.L3.pca.l1"
      - "int.L3.pca.l2"
      - "int.L3.pca.ratio"
      - "int.L3.pca.cov"
      - "int.L3.mass"
      - "int.L3.neighbours"
      - "int.L3.context.min"
      - "int.L3.context.max"
      - "int.L3.context.mean"
      - "int.L3.hist.0"
      - "int.L3.hist.1"
      - "int.L3.hist.2"
      - "int.L3.hist.3"
      - "int.L3.hist.4"
      - "int.L3.hist.5"
      - "int.L3.hist.6"
      - "int.L3.hist.7"
      - "int.L3.rel_haar.edge_h"
      - "int.L3.rel_haar.edge_v"
      - "int.L3.rel_haar.centre"
      - "int.L3.gabor.mean.0"
      - "int.L3.gabor.mean.1"
      - "int.L3.gabor.mean.2"
      - "int.L3.gabor.mean.3"
      - "int.L3.gabor.hist.0"
      - "int.L3.gabor.hist.1"
      - "int.L3.gabor.hist.2"
      - "int.L3.gabor.hist.3"
      - "int.L4.mean"
      - "int.L4.m2"
      - "int.L4.m3"
      - "int.L4.x"
      - "int.L4.y"
      - "int.L4.x.m2"
      - "int.L4.y.m2"
      - "int.L4.elongation"
      - "int.L4.rectangularity"
      - "int.L4.pca.l1"
      - "int.L4.pca.l2"
      - "int.L4.pca.ratio"
      - "int.L4.pca.cov"
      - "int.L4.mass"
      - "int.L4.neighbours"
      - "int.L4.context.min"
      - "int.L4.context.max"
      - "int.L4.context.mean"
      - "int.L4.hist.0"
      - "int.L4.hist.1"
      - "int.L4.hist.2"
      - "int.L4.hist.3"
      - "int.L4.hist.4"
      - "int.L4.hist.5"
      - "int.L4.hist.6"
      - "int.L4.hist.7"
      - "int.L4.rel_haar.edge_h"
      - "int.L4.rel_haar.edge_v"
      - "int.L4.rel_haar.centre"
      - "int.L4.gabor.mean.0"
      - "int.L4.gabor.mean.1"
      - "int.L4.gabor.mean.2"
      - "int.L4.gabor.mean.3"
      - "int.L4.gabor.hist.0"
      - "int.L4.gabor.hist.1"
      - "int.L4.gabor.hist.2"
      - "int.L4.gabor.hist.3"
      - "int.L5.mean"
      - "int.L5.m2"
      - "int.L5.m3"
      - "int.L5.x"
      - "int.L5.y"
      - "int.L5.x.m2"
      - "int.L5.y.m2"
      - "int.L5.elongation"
      - "int.L5.rectangularity"
      - "int.L5.pca.l1"
      - "int.L5.pca.l2"
      - "int.L5.pca.ratio"
      - "int.L5.pca.cov"
      - "int.L5.mass"
      - "int.L5.neighbours"
      - "int.L5.context.min"
      - "int.L5.context.max"
      - "int.L5.context.mean"
      - "int.L5.hist.0"
      - "int.L5.hist.1"
      - "int.L5.hist.2"
      - "int.L5.hist.3"
      - "int.L5.hist.4"
      - "int.L5.hist.5"
      - "int.L5.hist.6"
      - "int.L5.hist.7"
      - "int.L5.rel_haar.edge_h"
      - "int.L5.rel_haar.edge_v"
      - "int.L5.rel_haar.centre"
      - "int.L5.gabor.mean.0"
      - "int.L5.gabor.mean.1"
      - "int.L5.gabor.mean.2"
      - "int.L5.gabor.mean.3"
      - "int.L5.gabor.hist.0"
      - "int.L5.gabor.hist.1"
      - "int.L5.gabor.hist.2"
      - "int.L5.gabor.hist.3"
      - "int.L6.mean"
      - "int.L6.m2"
      - "int.L6.m3"
      - "int.L6.x"
      - "int.L6.y"
      - "int.L6.x.m2"
      - "int.L6.y.m2"
      - "int.L6.elongation"
      - "int.L6.rectangularity"
      - "int.L6.pca.l1"
      - "int.L6.pca.l2"
      - "int.L6.pca.ratio"
      - "int.L6.pca.cov"
      - "int.L6.mass"
      - "int.L6.neighbours"
      - "int.L6.context.min"
      - "int.L6.context.max"
      - "int.L6.context.mean"
      - "int.L6.hist.0"
      - "int.L6.hist.1"
      - "int.L6.hist.2"
      - "int.L6.hist.3"
      - "int.L6.hist.4"
      - "int.L6.hist.5"
      - "int.L6.hist.6"
      - "int.L6.hist.7"
      - "int.L6.rel_haar.edge_h"
      - "int.L6.rel_haar.edge_v"
      - "int.L6.rel_haar.centre"
      - "int.L6.gabor.mean.0"
      - "int.L6.gabor.mean.1"
      - "int.L6.gabor.mean.2"
      - "int.L6.gabor.mean.3"
      - "int.L6.gabor.hist.0"
      - "int.L6.gabor.hist.1"
      - "int.L6.gabor.hist.2"
      - "int.L6.gabor.hist.3"
   boost:
      format: 3
      is_classifier: 1
      var_all: 243
      var_count: 242
      ord_var_count: 242
      cat_var_count: 1
      training_params:
         boosting_type: RealAdaboost
         use_surrogates: 0
         max_categories: 10
         regression_accuracy: 9.9999997764825821e-03
         max_depth: 1
         min_sample_count: 10
         cross_validation_folds: 0
         weight_trimming_rate: 0.
      global_var_idx: 1
      var_idx: [ 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15,
          16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31,
          32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47,
          48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63,
          64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79,
          80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95,
          96, 97, 98, 99, 100, 101, 102, 103, 104, 105, 106, 107, 108,
          109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119, 120,
          121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132,
          133, 134, 135, 136, 137, 138, 139, 140, 141, 142, 143, 144,
          145, 146, 147, 148, 149, 150, 151, 152, 153, 154, 155, 156,
          157, 158, 159, 160, 161, 162, 163, 164, 165, 166, 167, 168,
          169, 170, 171, 172, 173, 174, 175, 176, 177, 178, 179, 180,
          181, 182, 183, 184, 185, 186, 187, 188, 189, 190, 191, 192,
          193, 194, 195, 196, 197, 198, 199, 200, 201, 202, 203, 204,
          205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216,
          217, 218, 219, 220, 221, 222, 223, 224, 225, 226, 227, 228,
          229, 230, 231, 232, 233, 234, 235, 236, 237, 238, 239, 240,
          241 ]
      var_type: [ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1 ]
      cat_ofs: [ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
          0, 0, 0 ]
      class_labels: [ 0, 1 ]
      missing_subst: [ 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.,
          0., 0., 0., 0., 0., 0., 0. ]
      ntrees: 100
      trees:
         -
            nodes:
               -
                  depth: 0
                  value: 3.1510424832131595e-02
                  splits:
                     - { var:209, quality:3.4841066598892212e-01,
                         le:6.0953235626220703e-01 }
               -
                  depth: 1
                  value: 4.4745351169742015e-01
               -
                  depth: 1
                  value: -1.3057980249909482e+00
         -
            nodes:
               -
                  depth: 0
                  value: 1.5947756860555987e-08
                  splits:
                     - { var:229, quality:3.1197059154510498e-01,
                         le:5.5690538883209229e-01 }
               -
                  depth: 1
                  value: 4.5345935239298923e-01
               -
                  depth: 1
                  value: -9.3843082839667036e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.3399209213502626e-09
                  splits:
                     - { var:206, quality:2.2452697157859802e-01,
                         le:2.4115691184997559e+00 }
               -
                  depth: 1
                  value: 9.0664862777390753e-01
               -
                  depth: 1
                  value: -3.2281621044134934e-01
         -
            nodes:
               -
                  depth: 0
                  value: 7.5170195058585861e-09
                  splits:
                     - { var:212, quality:1.6242012381553650e-01,
                         le:1.1038074493408203e+00 }
               -
                  depth: 1
                  value: -3.4123265156983679e-01
               -
                  depth: 1
                  value: 5.4175215121269249e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.5554604512285726e-10
                  splits:
                     - { var:184, quality:1.6748760640621185e-01,
                         le:1.3084213256835938e+01 }
               -
                  depth: 1
                  value: -5.2334441739839599e-01
               -
                  depth: 1
                  value: 3.6399852736070326e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.0970764805949340e-08
                  splits:
                     - { var:221, quality:1.1717701703310013e-01,
                         le:9.1779502868652344e+01 }
               -
                  depth: 1
                  value: 2.1470420356516856e-01
               -
                  depth: 1
                  value: -6.2430843050200180e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.4711513783899106e-09
                  splits:
                     - { var:98, quality:1.0345992445945740e-01,
                         le:8.1709700822830200e-01 }
               -
                  depth: 1
                  value: 1.0722181448646281e-01
               -
                  depth: 1
                  value: -2.0692926511221468e+00
         -
            nodes:
               -
                  depth: 0
                  value: -4.2857228895236579e-10
                  splits:
                     - { var:220, quality:9.2236198484897614e-02,
                         le:3.2598474621772766e-01 }
               -
                  depth: 1
                  value: 5.5735852250843010e-01
               -
                  depth: 1
                  value: -1.8433961718248781e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.2132084211405361e-09
                  splits:
                     - { var:231, quality:8.3884783089160919e-02,
                         le:-3.1990742683410645e-01 }
               -
                  depth: 1
                  value: -2.8473089037797739e-01
               -
                  depth: 1
                  value: 3.1230169918316575e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.8478997574691510e-09
                  splits:
                     - { var:224, quality:6.1968725174665451e-02,
                         le:9.9680018424987793e-01 }
               -
                  depth: 1
                  value: -8.3068158658828661e-02
               -
                  depth: 1
                  value: 9.6774947427826752e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.1520790322878746e-09
                  splits:
                     - { var:219, quality:5.4286364465951920e-02,
                         le:5.1500000000000000e+01 }
               -
                  depth: 1
                  value: -6.0681771269249431e-02
               -
                  depth: 1
                  value: 1.4500622962231478e+00
         -
            nodes:
               -
                  depth: 0
                  value: 8.3433770933559899e-10
                  splits:
                     - { var:160, quality:8.0209672451019287e-02,
                         le:1.3703301429748535e+01 }
               -
                  depth: 1
                  value: -4.5255249053162544e-01
               -
                  depth: 1
                  value: 1.9148247507822017e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.9934081782456649e-09
                  splits:
                     - { var:200, quality:1.1017124354839325e-01,
                         le:6.0626792907714844e+01 }
               -
                  depth: 1
                  value: 2.8226848575919755e-01
               -
                  depth: 1
                  value: -4.2438471435182629e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.6702604600109732e-09
                  splits:
                     - { var:210, quality:7.1418993175029755e-02,
                         le:1.1741188354790211e-03 }
               -
                  depth: 1
                  value: 1.6449576569845353e-01
               -
                  depth: 1
                  value: -4.6985007068940920e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.2118485425510412e-09
                  splits:
                     - { var:208, quality:6.0296352952718735e-02,
                         le:8.4483206272125244e-02 }
               -
                  depth: 1
                  value: 2.9444136171493968e-01
               -
                  depth: 1
                  value: -2.1386838112786230e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.2674674344461344e-09
                  splits:
                     - { var:213, quality:6.3839845359325409e-02,
                         le:7.2867625951766968e-01 }
               -
                  depth: 1
                  value: -8.7466916034919018e-02
               -
                  depth: 1
                  value: 9.3245097371773256e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5319300692603830e-09
                  splits:
                     - { var:14, quality:5.7023540139198303e-02,
                         le:4.2352561950683594e+01 }
               -
                  depth: 1
                  value: -5.2182258482417410e-01
               -
                  depth: 1
                  value: 1.1958769864177081e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.0800660377738060e-09
                  splits:
                     - { var:9, quality:4.5730032026767731e-02,
                         le:-3.6662948131561279e-01 }
               -
                  depth: 1
                  value: -2.5377314220773844e-01
               -
                  depth: 1
                  value: 1.8617383975811211e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.5571596652715301e-09
                  splits:
                     - { var:234, quality:4.5251078903675079e-02,
                         le:9.9660158157348633e+00 }
               -
                  depth: 1
                  value: -5.5069226141590455e-01
               -
                  depth: 1
                  value: 9.0561277370122970e-02
         -
            nodes:
               -
                  depth: 0
                  value: -8.4251317105028154e-10
                  splits:
                     - { var:221, quality:7.1633361279964447e-02,
                         le:6.5515968322753906e+01 }
               -
                  depth: 1
                  value: 2.1186537696336785e-01
               -
                  depth: 1
                  value: -3.5766053990295860e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.0886706219041613e-09
                  splits:
                     - { var:237, quality:6.3539311289787292e-02,
                         le:1.4043760681152344e+02 }
               -
                  depth: 1
                  value: -9.0665988440639236e-02
               -
                  depth: 1
                  value: 8.7266518273315807e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.5046559531226349e-09
                  splits:
                     - { var:235, quality:4.4960081577301025e-02,
                         le:6.8338714599609375e+01 }
               -
                  depth: 1
                  value: 1.5209585393145689e-01
               -
                  depth: 1
                  value: -3.0719100912623298e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.4608374488720678e-09
                  splits:
                     - { var:209, quality:5.9429567307233810e-02,
                         le:5.2362406253814697e-01 }
               -
                  depth: 1
                  value: 1.8484870431317818e-01
               -
                  depth: 1
                  value: -3.3740346725735765e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.1201292683728203e-09
                  splits:
                     - { var:236, quality:6.9487124681472778e-02,
                         le:1.8617556762695312e+02 }
               -
                  depth: 1
                  value: -1.5173169293981306e-01
               -
                  depth: 1
                  value: 4.9917694859382716e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.0815065230545828e-09
                  splits:
                     - { var:238, quality:4.3228477239608765e-02,
                         le:4.3827634304761887e-02 }
               -
                  depth: 1
                  value: -5.8619818722248640e-01
               -
                  depth: 1
                  value: 8.2187785809492306e-02
         -
            nodes:
               -
                  depth: 0
                  value: 1.9664243528139932e-09
                  splits:
                     - { var:226, quality:4.6678259968757629e-02,
                         le:9.9831414222717285e-01 }
               -
                  depth: 1
                  value: -5.8640574026347481e-02
               -
                  depth: 1
                  value: 1.0901102955020376e+00
         -
            nodes:
               -
                  depth: 0
                  value: -1.0917640137204775e-09
                  splits:
                     - { var:210, quality:4.0837198495864868e-02,
                         le:2.1098963916301727e-03 }
               -
                  depth: 1
                  value: 7.3411517065842896e-02
               -
                  depth: 1
                  value: -6.2887453099938428e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.1194605230260558e-09
                  splits:
                     - { var:168, quality:4.1599571704864502e-02,
                         le:2.1762500000000000e+02 }
               -
                  depth: 1
                  value: -4.1623591754137330e-02
               -
                  depth: 1
                  value: 5.7564577324623896e+00
         -
            nodes:
               -
                  depth: 0
                  value: 1.3164730746642150e-04
                  splits:
                     - { var:2, quality:4.0404077619314194e-02,
                         le:1.5890625000000000e+02 }
               -
                  depth: 1
                  value: 1.2380292522741634e-01
               -
                  depth: 1
                  value: -3.4085766558496189e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.4470914513852293e-10
                  splits:
                     - { var:95, quality:5.0162654370069504e-02,
                         le:3.5629134178161621e+00 }
               -
                  depth: 1
                  value: 1.8443938392556086e-01
               -
                  depth: 1
                  value: -2.8231973497662449e-01
         -
            nodes:
               -
                  depth: 0
                  value: -8.3270985800703395e-09
                  splits:
                     - { var:207, quality:4.3676048517227173e-02,
                         le:-5.2763107299804688e+01 }
               -
                  depth: 1
                  value: 1.1433823873745512e+00
               -
                  depth: 1
                  value: -5.3605403294034959e-02
         -
            nodes:
               -
                  depth: 0
                  value: -1.1251000144209836e-09
                  splits:
                     - { var:211, quality:4.2557608336210251e-02,
                         le:4.3421667069196701e-03 }
               -
                  depth: 1
                  value: -6.6066091194756843e-02
               -
                  depth: 1
                  value: 7.6686726053714616e-01
         -
            nodes:
               -
                  depth: 0
                  value: 9.4914120917063346e-10
                  splits:
                     - { var:207, quality:4.8375826328992844e-02,
                         le:5.6439151763916016e+01 }
               -
                  depth: 1
                  value: -7.3432203167826893e-02
               -
                  depth: 1
                  value: 7.9275317706424475e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.9222659612164249e-09
                  splits:
                     - { var:161, quality:4.7767400741577148e-02,
                         le:5.9938632965087891e+01 }
               -
                  depth: 1
                  value: 1.6594199109789889e-01
               -
                  depth: 1
                  value: -2.9910504149194816e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.3189312746069940e-09
                  splits:
                     - { var:233, quality:3.8907472044229507e-02,
                         le:6.5928087234497070e+00 }
               -
                  depth: 1
                  value: -7.9699168481402474e-02
               -
                  depth: 1
                  value: 5.3502436225426564e-01
         -
            nodes:
               -
                  depth: 0
                  value: 9.0285778845020389e-11
                  splits:
                     - { var:221, quality:3.4131906926631927e-02,
                         le:6.6960990905761719e+01 }
               -
                  depth: 1
                  value: 1.3875575726557868e-01
               -
                  depth: 1
                  value: -2.5281412918165419e-01
         -
            nodes:
               -
                  depth: 0
                  value: 7.5385462858927604e-09
                  splits:
                     - { var:183, quality:3.1006440520286560e-02,
                         le:2.2837042808532715e-01 }
               -
                  depth: 1
                  value: 3.5699729088773902e-01
               -
                  depth: 1
                  value: -9.0760587488509056e-02
         -
            nodes:
               -
                  depth: 0
                  value: 2.8368829427262062e-09
                  splits:
                     - { var:173, quality:3.7471607327461243e-02,
                         le:1.9963196245953441e-04 }
               -
                  depth: 1
                  value: 1.8095644666712304e-01
               -
                  depth: 1
                  value: -2.1247118262144907e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.4048606187008104e-09
                  splits:
                     - { var:138, quality:3.6340575665235519e-02,
                         le:4.8331478238105774e-01 }
               -
                  depth: 1
                  value: 5.2646501622245012e-01
               -
                  depth: 1
                  value: -7.5432808916560373e-02
         -
            nodes:
               -
                  depth: 0
                  value: 6.0519256236413646e-10
                  splits:
                     - { var:221, quality:3.7142880260944366e-02,
                         le:1.8802787780761719e+01 }
               -
                  depth: 1
                  value: -2.4499244103565951e-01
               -
                  depth: 1
                  value: 1.5587984125459445e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.7343599919665495e-09
                  splits:
                     - { var:216, quality:3.2569404691457748e-02,
                         le:1.2371776252985001e-01 }
               -
                  depth: 1
                  value: -3.0585986763865497e-01
               -
                  depth: 1
                  value: 1.1022904017785971e-01
         -
            nodes:
               -
                  depth: 0
                  value: 8.0855166940801874e-10
                  splits:
                     - { var:217, quality:2.9238222166895866e-02,
                         le:8.9700310491025448e-04 }
               -
                  depth: 1
                  value: -4.5180686477746375e-02
               -
                  depth: 1
                  value: 7.7111976824220341e-01
         -
            nodes:
               -
                  depth: 0
                  value: -8.8608431781622273e-10
                  splits:
                     - { var:185, quality:2.7954835444688797e-02,
                         le:1.7859667539596558e+00 }
               -
                  depth: 1
                  value: 4.9516966526385708e-01
               -
                  depth: 1
                  value: -6.1071303360151138e-02
         -
            nodes:
               -
                  depth: 0
                  value: -9.9000979734455224e-10
                  splits:
                     - { var:14, quality:3.6719292402267456e-02,
                         le:7.6449134826660156e+01 }
               -
                  depth: 1
                  value: 2.3584778954795127e-01
               -
                  depth: 1
                  value: -1.5991610004930953e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.0955868883450019e-09
                  splits:
                     - { var:14, quality:5.2649162709712982e-02,
                         le:4.3852539062500000e+01 }
               -
                  depth: 1
                  value: -4.9384648933426267e-01
               -
                  depth: 1
                  value: 1.1565242183577376e-01
         -
            nodes:
               -
                  depth: 0
                  value: -6.3596999929005717e-10
                  splits:
                     - { var:239, quality:3.6373168230056763e-02,
                         le:3.3784169703722000e-02 }
               -
                  depth: 1
                  value: 4.9839891806562603e-01
               -
                  depth: 1
                  value: -7.9089546911547154e-02
         -
            nodes:
               -
                  depth: 0
                  value: -3.4641779009904231e-09
                  splits:
                     - { var:240, quality:3.1144715845584869e-02,
                         le:5.1317131519317627e-01 }
               -
                  depth: 1
                  value: 1.1031313698539429e-01
               -
                  depth: 1
                  value: -2.9145599114280657e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.0017951335174569e-09
                  splits:
                     - { var:208, quality:4.3278768658638000e-02,
                         le:1.4463280141353607e-01 }
               -
                  depth: 1
                  value: 1.6530835307502767e-01
               -
                  depth: 1
                  value: -2.7060397435248029e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.8671038014117751e-09
                  splits:
                     - { var:232, quality:3.4001979976892471e-02,
                         le:-1.5775563716888428e+00 }
               -
                  depth: 1
                  value: 3.7529198449133766e-01
               -
                  depth: 1
                  value: -9.5101221430989730e-02
         -
            nodes:
               -
                  depth: 0
                  value: 2.9861895089666580e-09
                  splits:
                     - { var:172, quality:2.4690143764019012e-02,
                         le:8.3107924461364746e-01 }
               -
                  depth: 1
                  value: 2.5319018316438589e-02
               -
                  depth: 1
                  value: -2.1922815987622837e+00
         -
            nodes:
               -
                  depth: 0
                  value: 1.9175261375057470e-10
                  splits:
                     - { var:228, quality:2.5842070579528809e-02,
                         le:2.1598272724077106e-04 }
               -
                  depth: 1
                  value: 3.6135314922719451e-02
               -
                  depth: 1
                  value: -8.9827823264191886e-01
         -
            nodes:
               -
                  depth: 0
                  value: -8.1146622820449793e-10
                  splits:
                     - { var:190, quality:3.0105093494057655e-02,
                         le:4.0560653433203697e-03 }
               -
                  depth: 1
                  value: -3.9790869454521725e-02
               -
                  depth: 1
                  value: 9.8910920615296072e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.0697850949879185e-09
                  splits:
                     - { var:237, quality:2.6038782671093941e-02,
                         le:6.8189773559570312e+01 }
               -
                  depth: 1
                  value: 1.1835289392936385e-01
               -
                  depth: 1
                  value: -2.2474504234815601e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.7867772752656729e-09
                  splits:
                     - { var:15, quality:2.3883422836661339e-02,
                         le:-1.7586914062500000e+01 }
               -
                  depth: 1
                  value: 5.9888011942805941e-01
               -
                  depth: 1
                  value: -4.4567156706902172e-02
         -
            nodes:
               -
                  depth: 0
                  value: 3.6012037783271626e-10
                  splits:
                     - { var:15, quality:3.7682060152292252e-02,
                         le:-6.6582030057907104e-01 }
               -
                  depth: 1
                  value: -2.3133755906278233e-01
               -
                  depth: 1
                  value: 1.6732756029080287e-01
         -
            nodes:
               -
                  depth: 0
                  value: 5.5335120623613855e-09
                  splits:
                     - { var:9, quality:2.9557473957538605e-02,
                         le:7.0781248807907104e-01 }
               -
                  depth: 1
                  value: 1.2089441251026947e-01
               -
                  depth: 1
                  value: -2.5081002492932103e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.5997393059555331e-09
                  splits:
                     - { var:237, quality:3.0372137203812599e-02,
                         le:2.7824203491210938e+01 }
               -
                  depth: 1
                  value: -2.4572677752332694e-01
               -
                  depth: 1
                  value: 1.2675354018952131e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.4229450930616748e-09
                  splits:
                     - { var:222, quality:2.5681812316179276e-02,
                         le:1.8597579956054688e+01 }
               -
                  depth: 1
                  value: 1.0105580830926100e-01
               -
                  depth: 1
                  value: -2.6075274647941565e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.5250785970409972e-09
                  splits:
                     - { var:208, quality:2.1034842357039452e-02,
                         le:8.4985643625259399e-01 }
               -
                  depth: 1
                  value: 4.2604868891883724e-02
               -
                  depth: 1
                  value: -5.4136152399958826e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.9248893827684108e-10
                  splits:
                     - { var:196, quality:2.2408779710531235e-02,
                         le:1.2721132278442383e+01 }
               -
                  depth: 1
                  value: -3.7559873679100519e-02
               -
                  depth: 1
                  value: 6.8831032442126228e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.0933946740067974e-10
                  splits:
                     - { var:85, quality:2.4818377569317818e-02,
                         le:1.3932828903198242e+00 }
               -
                  depth: 1
                  value: 5.3895736813698719e-02
               -
                  depth: 1
                  value: -4.9849720345516385e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.0512059536318889e-10
                  splits:
                     - { var:8, quality:2.3775691166520119e-02,
                         le:2.0204969787597656e+02 }
               -
                  depth: 1
                  value: 4.8558781728273825e-02
               -
                  depth: 1
                  value: -5.3607587296984982e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.8604874837507011e-10
                  splits:
                     - { var:1, quality:3.4828424453735352e-02,
                         le:4.7749194502830505e-01 }
               -
                  depth: 1
                  value: 1.5056862915632879e-01
               -
                  depth: 1
                  value: -2.3742070321212963e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.3080905820097830e-09
                  splits:
                     - { var:172, quality:3.5182684659957886e-02,
                         le:1.5272653102874756e-01 }
               -
                  depth: 1
                  value: -2.8848115973561067e-01
               -
                  depth: 1
                  value: 1.2598524821600324e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.2734700218254975e-09
                  splits:
                     - { var:16, quality:2.3180868476629257e-02,
                         le:6.1523437500000000e-02 }
               -
                  depth: 1
                  value: 1.4977189445018771e-01
               -
                  depth: 1
                  value: -1.5721258032282745e-01
         -
            nodes:
               -
                  depth: 0
                  value: 6.1538774072765700e-11
                  splits:
                     - { var:133, quality:2.0284017547965050e-02,
                         le:1.4986513137817383e+01 }
               -
                  depth: 1
                  value: -4.5487047810033404e-02
               -
                  depth: 1
                  value: 4.7999179444666412e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.3690417707137273e-09
                  splits:
                     - { var:169, quality:2.7209259569644928e-02,
                         le:8.7271890640258789e+00 }
               -
                  depth: 1
                  value: 1.0482165195358185e-01
               -
                  depth: 1
                  value: -2.6667338702710719e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.1924014277751341e-10
                  splits:
                     - { var:209, quality:2.4013057351112366e-02,
                         le:4.2929214239120483e-01 }
               -
                  depth: 1
                  value: 1.3788153327127672e-01
               -
                  depth: 1
                  value: -1.7708764862634546e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.0109313376188480e-09
                  splits:
                     - { var:233, quality:2.1484199911355972e-02,
                         le:2.2927289828658104e-02 }
               -
                  depth: 1
                  value: 1.4641366833125441e-01
               -
                  depth: 1
                  value: -1.4887351660584514e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.7774087397201520e-09
                  splits:
                     - { var:225, quality:2.2443849593400955e-02,
                         le:4.3700122833251953e-01 }
               -
                  depth: 1
                  value: -7.6397601220982297e-02
               -
                  depth: 1
                  value: 3.0332030511117458e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.4039736866503123e-09
                  splits:
                     - { var:199, quality:1.9751235842704773e-02,
                         le:1.7693353271484375e+02 }
               -
                  depth: 1
                  value: -8.0956174888647162e-02
               -
                  depth: 1
                  value: 2.4956231430200373e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.2690911320593045e-09
                  splits:
                     - { var:236, quality:2.6188656687736511e-02,
                         le:3.4561019897460938e+02 }
               -
                  depth: 1
                  value: 4.4830264948080886e-02
               -
                  depth: 1
                  value: -6.6936941159852181e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.0600503567696848e-09
                  splits:
                     - { var:174, quality:2.1043684333562851e-02,
                         le:1.3966290280222893e-03 }
               -
                  depth: 1
                  value: -7.0731339967542661e-02
               -
                  depth: 1
                  value: 3.0733608322636707e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.5404351095005712e-11
                  splits:
                     - { var:177, quality:2.5109196081757545e-02,
                         le:1.9582237582653761e-03 }
               -
                  depth: 1
                  value: 5.1837196067536388e-02
               -
                  depth: 1
                  value: -5.2926557183575718e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.1581183460349870e-09
                  splits:
                     - { var:236, quality:2.1441172808408737e-02,
                         le:2.0901358032226562e+02 }
               -
                  depth: 1
                  value: -6.8713530972271036e-02
               -
                  depth: 1
                  value: 3.2334469204866467e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.4215482893533390e-09
                  splits:
                     - { var:184, quality:1.9469393417239189e-02,
                         le:6.6316764831542969e+01 }
               -
                  depth: 1
                  value: 9.0857406589551826e-02
               -
                  depth: 1
                  value: -2.1827622834959789e-01
         -
            nodes:
               -
                  depth: 0
                  value: -4.5473042019211833e-10
                  splits:
                     - { var:233, quality:2.2855527698993683e-02,
                         le:2.1911670684814453e+01 }
               -
                  depth: 1
                  value: -3.4417863230477845e-02
               -
                  depth: 1
                  value: 8.0051080052329415e-01
         -
            nodes:
               -
                  depth: 0
                  value: -1.8672580152246373e-10
                  splits:
                     - { var:219, quality:1.8224485218524933e-02,
                         le:5.9500000000000000e+01 }
               -
                  depth: 1
                  value: -1.8226503152735055e-02
               -
                  depth: 1
                  value: 5.7564577324623896e+00
         -
            nodes:
               -
                  depth: 0
                  value: 5.7636726740744300e-05
                  splits:
                     - { var:218, quality:2.5341447442770004e-02,
                         le:7.1794870309531689e-03 }
               -
                  depth: 1
                  value: 9.7072188426323813e-02
               -
                  depth: 1
                  value: -2.6822843159327453e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.1438940330083234e-10
                  splits:
                     - { var:211, quality:3.2196145504713058e-02,
                         le:5.9203233104199171e-04 }
               -
                  depth: 1
                  value: -1.9399836328106981e-01
               -
                  depth: 1
                  value: 1.6964667008455039e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.0165350883792774e-09
                  splits:
                     - { var:224, quality:2.4226134642958641e-02,
                         le:9.9680018424987793e-01 }
               -
                  depth: 1
                  value: -5.0148727804573225e-02
               -
                  depth: 1
                  value: 5.2752980416097017e-01
         -
            nodes:
               -
                  depth: 0
                  value: 3.6481413312609865e-09
                  splits:
                     - { var:14, quality:2.4536637589335442e-02,
                         le:4.1009277343750000e+01 }
               -
                  depth: 1
                  value: -3.7200489271658482e-01
               -
                  depth: 1
                  value: 6.9082400884393075e-02
         -
            nodes:
               -
                  depth: 0
                  value: -1.1764994535531072e-10
                  splits:
                     - { var:139, quality:2.3622885346412659e-02,
                         le:2.2752526402473450e-01 }
               -
                  depth: 1
                  value: 4.1857474344939238e-01
               -
                  depth: 1
                  value: -5.9765650712212029e-02
         -
            nodes:
               -
                  depth: 0
                  value: 1.2470957598375197e-10
                  splits:
                     - { var:168, quality:1.8606070429086685e-02,
                         le:7.9855560302734375e+01 }
               -
                  depth: 1
                  value: 1.6946697361114799e-01
               -
                  depth: 1
                  value: -1.1129804354384976e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.5907380618078030e-09
                  splits:
                     - { var:17, quality:2.4445647373795509e-02,
                         le:-6.8678870797157288e-02 }
               -
                  depth: 1
                  value: -1.9825545208993117e-01
               -
                  depth: 1
                  value: 1.2557093113467857e-01
         -
            nodes:
               -
                  depth: 0
                  value: -5.1930384706747586e-09
                  splits:
                     - { var:135, quality:2.1705439314246178e-02,
                         le:6.4081156253814697e-01 }
               -
                  depth: 1
                  value: 7.6556777626163919e-02
               -
                  depth: 1
                  value: -2.9210867740662261e-01
         -
            nodes:
               -
                  depth: 0
                  value: 7.0373484812357439e-11
                  splits:
                     - { var:138, quality:1.8890608102083206e-02,
                         le:3.7638890743255615e-01 }
               -
                  depth: 1
                  value: 5.1587277167626489e-01
               -
                  depth: 1
                  value: -3.9831960830481031e-02
         -
            nodes:
               -
                  depth: 0
                  value: 1.1628631377624830e-09
                  splits:
                     - { var:146, quality:1.6999239102005959e-02,
                         le:2.8057496547698975e+00 }
               -
                  depth: 1
                  value: 7.1030144165802681e-02
               -
                  depth: 1
                  value: -2.4448406593384639e-01
         -
            nodes:
               -
                  depth: 0
                  value: -2.2606796485949816e-09
                  splits:
                     - { var:124, quality:2.1362043917179108e-02,
                         le:1.8044462203979492e+01 }
               -
                  depth: 1
                  value: -1.9185944348697770e-01
               -
                  depth: 1
                  value: 1.1318586349929834e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.1271253064698466e-10
                  splits:
                     - { var:125, quality:2.1467307582497597e-02,
                         le:3.1272521972656250e+01 }
               -
                  depth: 1
                  value: 1.8189871899570401e-01
               -
                  depth: 1
                  value: -1.1988777665240115e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.3453579023840007e-09
                  splits:
                     - { var:205, quality:2.5270245969295502e-02,
                         le:1.5987179565429688e+02 }
               -
                  depth: 1
                  value: 1.1649396404585965e-01
               -
                  depth: 1
                  value: -2.2145416862599768e-01
         -
            nodes:
               -
                  depth: 0
                  value: 2.4943957948006093e-09
                  splits:
                     - { var:131, quality:2.4311294779181480e-02,
                         le:1.0316403198242188e+02 }
               -
                  depth: 1
                  value: -1.3713210782848473e-01
               -
                  depth: 1
                  value: 1.8032303696538179e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.2706378155710954e-09
                  splits:
                     - { var:9, quality:1.8117563799023628e-02,
                         le:-2.4609375000000000e-01 }
               -
                  depth: 1
                  value: -1.5326462428247034e-01
               -
                  depth: 1
                  value: 1.1970363292029118e-01
         -
            nodes:
               -
                  depth: 0
                  value: -3.6102504332435784e-10
                  splits:
                     - { var:120, quality:1.7431691288948059e-02,
                         le:-1.2561111450195312e+00 }
               -
                  depth: 1
                  value: 2.6044950588939852e-01
               -
                  depth: 1
                  value: -6.8542951926463508e-02
         -
            nodes:
               -
                  depth: 0
                  value: -1.9739654359429361e-10
                  splits:
                     - { var:214, quality:1.6833154484629631e-02,
                         le:5.9804795309901237e-03 }
               -
                  depth: 1
                  value: 3.2885573186524839e-02
               -
                  depth: 1
                  value: -5.6551108709386355e-01
         -
            nodes:
               -
                  depth: 0
                  value: 4.7858561535296149e-10
                  splits:
                     - { var:170, quality:1.8950708210468292e-02,
                         le:-5.6390621185302734e+01 }
               -
                  depth: 1
                  value: 7.7449893646310619e-01
               -
                  depth: 1
                  value: -2.9183961139563473e-02
         -
            nodes:
               -
                  depth: 0
                  value: 2.0040014088598889e-10
                  splits:
                     - { var:126, quality:1.8191909417510033e-02,
                         le:8.3648498535156250e+01 }
               -
                  depth: 1
                  value: 7.7719443075822153e-02
               -
                  depth: 1
                  value: -2.3899116749334892e-01
         -
            nodes:
               -
                  depth: 0
                  value: 1.2850214209521696e-09
                  splits:
                     - { var:234, quality:1.9233368337154388e-02,
                         le:8.3114624023437500e+02 }
               -
                  depth: 1
                  value: -2.1431702201712283e-02
               -
                  depth: 1
                  value: 1.4595407922186330e+00
         -
            nodes:
               -
                  depth: 0
                  value: 3.7008396333763680e-10
                  splits:
                     - { var:8, quality:1.9201025366783142e-02,
                         le:7.5435546875000000e+01 }
               -
                  depth: 1
                  value: 1.8530018233672282e-01
               -
                  depth: 1
                  value: -1.0519073832026665e-01
         -
            nodes:
               -
                  depth: 0
                  value: -9.6615643356921457e-10
                  splits:
                     - { var:157, quality:2.2510847076773643e-02,
                         le:-3.1782406568527222e-01 }
               -
                  depth: 1
                  value: -1.8187020248903582e-01
               -
                  depth: 1
                  value: 1.2579529892988109e-01
