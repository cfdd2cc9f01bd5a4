/*
 * camera_file.h -- read one camera: a 3x4 pixel projection matrix,
 * x_pix ~ P_pix (X_world, 1), written as three lines of four numbers (the
 * Oxford VGG ".P" format).  Separators, comments and blank lines follow
 * record_reader.h.
 */
#ifndef OPTRI_SERVICE_CAMERA_FILE_H
#define OPTRI_SERVICE_CAMERA_FILE_H

#include <stddef.h>

/*
 * Read path into P_pix.  The line structure is enforced, not just the count
 * of twelve numbers: a 4x3 matrix (its transpose) also holds twelve, and
 * reading it row by row would give a wrong camera without any error.
 * Whether the matrix has full rank is for optri_rig_init() to say.
 *
 * @param[in]  path      the file.
 * @param[out] P_pix     the matrix; unspecified on failure.
 * @param[out] err       on failure, what is wrong (without the file name),
 *                       e.g. "line 2: expected 4 numbers, found 3".
 * @return 0 on success, -1 on failure.
 */
int camera_file_read(const char *path, double P_pix[3][4], char *err, size_t err_size);

#endif /* OPTRI_SERVICE_CAMERA_FILE_H */
