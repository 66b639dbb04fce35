/* Built against an installed ld-c (pkg-config) by check_install.cmake: the installed header, the
 * SONAME'd library and the .pc file are enough for a C program. */
#include <ld/ld.h>

#include <math.h>
#include <stdio.h>

int main(void)
{
    ld_model model;
    double xy[2] = { 0.0, 0.0 }, back[2];
    model.struct_size = sizeof model;
    if (ld_version() != LD_VERSION) {
        fprintf(stderr, "header %d, library %d\n", LD_VERSION, ld_version());
        return 1;
    }
    if (ld_model_from_p(1.0, 640, 480, &model) != LD_OK || ld_undistort_points(&model, xy, back, 1) != LD_OK ||
        ld_distort_points(&model, back, back, 1) != LD_OK || fabs(back[0]) > 1e-9 || fabs(back[1]) > 1e-9) {
        fprintf(stderr, "installed ld-c misbehaves: %s\n", ld_last_error_message());
        return 1;
    }
    printf("installed ld-c %d works\n", ld_version());
    return 0;
}
