/* The C API from the same installed package (ld::ld_c): version and a model from p. */
#include <ld/ld.h>
#include <stdio.h>

int main(void)
{
    ld_model model;
    model.struct_size = sizeof model;
    if (ld_version() <= 0 || ld_model_from_p(1.0, 640, 480, &model) != LD_OK)
    {
        fprintf(stderr, "ld consumer (C): %s\n", ld_last_error_message());
        return 1;
    }
    printf("ld consumer (C): library version %d, k1 = %g for p = 1 at 640x480\n", ld_version(), model.k1);
    return 0;
}
