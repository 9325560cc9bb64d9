/* The HDF5 calls the readers and writers of solver/io share: scalar attributes, datasets with
 * "units" and "description", fixed-length strings, path tests and the error-stack switch.
 * Strings are stored as scalar fixed-length C strings of strlen + 1 bytes, NUL-terminated
 * (what h5py reads as bytes). Every writer returns 0 on success and a negative value on
 * failure; none prints (the HDF5 error stack is off around the callers, gf_h5_quiet). */
#ifndef GF_H5_UTIL_H
#define GF_H5_UTIL_H

#include <hdf5.h>

/* The HDF5 automatic error printing, switched off between gf_h5_quiet and gf_h5_restore. */
typedef struct gf_h5_errors {
    H5E_auto2_t func;
    void *data;
} gf_h5_errors;
void gf_h5_quiet(gf_h5_errors *saved);
void gf_h5_restore(const gf_h5_errors *saved);

/* Scalar attributes on the object obj (replacing one of the same name). */
int gf_h5_attr_string(hid_t obj, const char *name, const char *value);
int gf_h5_attr_double(hid_t obj, const char *name, double value);

/* Failures of gf_h5_write_dataset and gf_h5_write_string. */
enum { GF_H5_EDATASET = -1, GF_H5_EATTRIBUTE = -2 };

/* Dataset name under loc of the memory type type and rank dims (rank 0: a scalar), data written
 * when it has elements, then the attributes "units" and "description" (each left out when NULL).
 * lcpl: link-creation properties (H5P_DEFAULT, or one that creates the intermediate groups). */
int gf_h5_write_dataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data,
                        hid_t lcpl, const char *units, const char *description);
/* A scalar string dataset (its "description" left out when NULL). */
int gf_h5_write_string(hid_t loc, const char *name, const char *value, hid_t lcpl, const char *description);

/* 1 if every link of the absolute or relative path exists (no HDF5 error on a missing group). */
int gf_h5_exists(hid_t loc, const char *path);
/* Number of elements of the dataset name under loc, or -1 when it is missing or cannot be opened. */
long gf_h5_dataset_size(hid_t loc, const char *name);
/* The whole dataset name as doubles into out, sized by the caller (gf_h5_dataset_size): 0, or a
 * negative value when it cannot be read. */
int gf_h5_read_doubles(hid_t loc, const char *name, double *out);
/* Scalar attribute name of obj under loc (obj "." for loc itself): the value, or NaN when missing. */
double gf_h5_read_attr_double(hid_t loc, const char *obj, const char *name);
/* Fixed-length string attribute name of loc, allocated (free it), or NULL when missing. */
char *gf_h5_read_attr_string(hid_t loc, const char *name);

#endif
