/* kindsl benchmark harness: the uniform C interface between the timing program
 * (bench_main.cpp) and one implementation of kindsl-generated code.
 *
 * Per robot, kindsl.bench writes adapters (adapter_c.c.j2, adapter_cpp.cpp.j2)
 * that fill one kb_impl table per implementation ("c", "cpp", "cpp-native").
 * `prepare` copies the states into the implementation's own argument types
 * once, before anything is checked or timed; `run(i)` computes one function
 * for state i into the adapter's output (returning its first value, summed
 * into a checksum), and `read` copies that output out, row-major, in our
 * layout:
 *   rnea: floating [base wrench (6, [torque; force]); tau (n)], fixed: tau (n)
 *   crba: M, (6+)n x (6+)n, base block first [angular; linear]
 *   aba:  floating [base acceleration (6); qdd (n)], fixed: qdd (n)
 *   fk:   per frame (the generated frame order), base_T_frame 4 x 4
 *   jac:  6 x n, rows [angular; linear], of the Jacobian link, base coordinates
 *   rnea_derivatives: dtau_dq (m x n), dtau_dqd (m x m), M (m x m), floating also
 *         dtau_dgravity (m x 3); m = (6+)n, rows [base wrench; tau], velocity columns
 *         [base velocity; qd] (kindsl.algorithms.derivatives)
 *   aba_derivatives: [base acceleration; qdd] (m), dqdd_dq (m x n), dqdd_dqd (m x m),
 *         dqdd_dtau (m x n)
 *
 * Conventions (ours, Featherstone): spatial vectors [angular; linear]; a
 * floating base's velocity and acceleration in base coordinates; gravity in
 * base coordinates.
 */
#ifndef KB_API_H
#define KB_API_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct kb_state {
    const double* q;       /* n joint positions */
    const double* qd;      /* n joint velocities */
    const double* qdd;     /* n joint accelerations (inverse dynamics input) */
    const double* tau;     /* n joint forces (forward dynamics input) */
    const double* base_v;  /* 6, floating base velocity [omega; v] (base coords) */
    const double* base_a;  /* 6, floating base acceleration (inverse dynamics input) */
    const double* gravity; /* 3, gravity acceleration in base coordinates */
} kb_state;

typedef struct kb_fn_entry {
    double (*run)(long i);
    void (*read)(double* out);
    int size;
} kb_fn_entry;

/* A null entry: that function was not generated for this implementation. */
typedef struct kb_impl {
    const char* name;
    void (*prepare)(const kb_state* states, long n);
    const kb_fn_entry* rnea;
    const kb_fn_entry* crba;
    const kb_fn_entry* aba;
    const kb_fn_entry* fk;
    const kb_fn_entry* jac;
    const kb_fn_entry* rnea_derivatives;
    const kb_fn_entry* aba_derivatives;
} kb_impl;

#ifdef __cplusplus
}
#endif

#endif
