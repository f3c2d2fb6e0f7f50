/* regrasp.h: the C ABI of the regrasp planner (libregrasp_query). Written by hand; the test
 * query/tests/ffi.rs checks that every exported function is declared here.
 *
 * Every returned string is freed with regrasp_string_free. No function unwinds or aborts on bad
 * input: errors come back as JSON {"error": "..."} or, for regrasp_open, through `error`.
 * A planner is not thread-safe: use one per thread. */
#ifndef REGRASP_H
#define REGRASP_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* An open planner: the graph database, the cell and a cache of loaded graphs. */
typedef struct RegraspPlanner RegraspPlanner;

/* Opens the database (read-only) and the cell description file. Returns NULL on failure and,
 * if `error` is not NULL, stores a message there (free it with regrasp_string_free); on success
 * *error is set to NULL. */
RegraspPlanner *regrasp_open(const char *db_path, const char *cell_path, char **error);

/* Plans one task. `supports`: "plane", "plane,pin", "plane,gripper", ... ; `k`: 0 for every
 * grasp, else the cluster count; `start` and `goal`: {placement id, x (m), y (m), yaw (rad)}
 * of a plane placement on the table. Returns the plan as JSON ("found", "regrasps", "steps",
 * "reason", "timing", ...), or {"error": "..."} for bad input. Never NULL except when out of
 * memory. */
char *regrasp_plan(RegraspPlanner *planner, const char *object, const char *supports, uint32_t k,
                   const double start[4], const double goal[4]);

/* Frees a string returned by this library; NULL is ignored. */
void regrasp_string_free(char *s);

/* Closes a planner; NULL is ignored. */
void regrasp_close(RegraspPlanner *planner);

/* The database schema version this library reads. */
uint32_t regrasp_schema_version(void);

#ifdef __cplusplus
}
#endif

#endif /* REGRASP_H */
