/* Plans one task through the C ABI and prints the JSON, then exercises the error paths.
 * Usage: plan DB CELL. Output, one line each: "plan <json>", "bad_object <json>",
 * "bad_pose <json>", "null_planner <json>", "open_error <message>", "schema <version>". */
#include <stdio.h>
#include <stdlib.h>
#include "regrasp.h"

static void print_and_free(const char *label, char *s) {
    printf("%s %s\n", label, s ? s : "(null)");
    regrasp_string_free(s);
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s DB CELL\n", argv[0]);
        return 2;
    }
    char *error = NULL;
    RegraspPlanner *planner = regrasp_open(argv[1], argv[2], &error);
    if (!planner) {
        fprintf(stderr, "open failed: %s\n", error ? error : "?");
        regrasp_string_free(error);
        return 1;
    }
    /* The bar lying on its -x face, turned onto its -y face at the same spot. */
    const double start[4] = {2, 0.5, 0.1, 0.0};
    const double goal[4] = {4, 0.5, 0.1, 0.0};
    print_and_free("plan", regrasp_plan(planner, "bar", "plane,gripper", 0, start, goal));
    print_and_free("bad_object", regrasp_plan(planner, "nut", "plane", 0, start, goal));
    const double nan_pose[4] = {2, 0.0 / 0.0, 0.1, 0.0};
    print_and_free("bad_pose", regrasp_plan(planner, "bar", "plane", 0, nan_pose, goal));
    print_and_free("null_planner", regrasp_plan(NULL, "bar", "plane", 0, start, goal));
    print_and_free("null_pose", regrasp_plan(planner, "bar", "plane", 0, NULL, goal));
    regrasp_close(planner);
    regrasp_close(NULL);
    regrasp_string_free(NULL);

    RegraspPlanner *none = regrasp_open("/nonexistent/regrasp.sqlite", argv[2], &error);
    printf("open_error %s %s\n", none ? "opened" : "null", error ? error : "(no message)");
    regrasp_string_free(error);
    printf("schema %u\n", regrasp_schema_version());
    return 0;
}
