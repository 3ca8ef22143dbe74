// The AO's look, applied once at the end: (1 - intensity (1 - ao))^power, in [0, 1].
#pragma once
uniform float u_intensity;
uniform float u_power;

float ao_shape(float ao) {
    return pow(clamp(1.0 - u_intensity * (1.0 - ao), 0.0, 1.0), u_power);
}
