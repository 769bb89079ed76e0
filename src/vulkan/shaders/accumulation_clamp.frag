// SPDX-License-Identifier: Apache-2.0
// end_accumulation's last pass: the accumulation's negative values (fp32 cancellation of the
// ± sums) clamped to 0.  The pipeline blends with VK_BLEND_OP_MAX, so dst = max(0, dst) in place
// (no read of the attachment being written).
#version 450
layout(location = 0) out vec4 out_color;
void main() { out_color = vec4(0.0); }
