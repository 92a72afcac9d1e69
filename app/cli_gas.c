/* cli_gas.c: `sabot gas`, the compressible-flow calculator over gasdyn.h. Parses one subcommand
 * and its numbers (degrees on the command line, radians in the library), prints an aligned table
 * or one JSON object (jansson). Depends on gasdyn.h, version.h, cli.h, jansson. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "cli.h"
#include "sabot/gasdyn.h"
#include "sabot/units.h"
#include "sabot/version.h"

#define GAS_MAX_POS 2
#define GAS_MAX_FIELDS 12
#define GAS_ERRLEN 256

/* Options a subcommand accepts besides --gamma, --json, --help. */
enum { OPT_STRONG = 1u, OPT_BRANCH = 2u };

typedef struct gas_args {
    double gamma;
    int json, strong, subsonic, supersonic;
    double pos[GAS_MAX_POS];
} gas_args;

/* One line of output: a table row and a JSON member. A NULL sval means a number. */
typedef struct gas_field {
    const char *label, *key, *unit, *sval;
    double val;
} gas_field;

typedef struct gas_out {
    gas_field f[GAS_MAX_FIELDS];
    int n;
} gas_out;

static void put_num(gas_out *o, const char *label, const char *key, double v, const char *unit)
{
    if (o->n < GAS_MAX_FIELDS) o->f[o->n++] = (gas_field){label, key, unit, NULL, v};
}

static void put_str(gas_out *o, const char *label, const char *key, const char *s)
{
    if (o->n < GAS_MAX_FIELDS) o->f[o->n++] = (gas_field){label, key, "", s, 0.0};
}

typedef int (*gas_run_fn)(const gas_args *a, gas_out *o, char *err, size_t errlen);

typedef struct gas_sub {
    const char *name;
    const char *pos_names[GAS_MAX_POS];
    int npos;
    unsigned opts;
    const char *synopsis; /* after `sabot gas NAME` */
    const char *brief;    /* one line of `sabot gas --help` */
    const char *summary;  /* `sabot gas NAME --help` */
    gas_run_fn run;
} gas_sub;

/* ---- the subcommands ---- */

static int run_isentropic(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    sb_isentropic r;
    int rc = sb_gas_isentropic_msg(a->pos[0], a->gamma, &r, err, errlen);
    if (rc) return rc;
    put_num(o, "M", "M", a->pos[0], "");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "p/p0", "p_p0", r.p_p0, "");
    put_num(o, "T/T0", "T_T0", r.T_T0, "");
    put_num(o, "rho/rho0", "rho_rho0", r.rho_rho0, "");
    put_num(o, "A/A*", "A_Astar", r.A_Astar, "");
    return SB_OK;
}

static int run_normal(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    sb_normal_shock r;
    int rc = sb_gas_normal_shock_msg(a->pos[0], a->gamma, &r, err, errlen);
    if (rc) return rc;
    put_num(o, "M1", "M", a->pos[0], "");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "M2", "M2", r.M2, "");
    put_num(o, "p2/p1", "p2_p1", r.p2_p1, "");
    put_num(o, "rho2/rho1", "rho2_rho1", r.rho2_rho1, "");
    put_num(o, "T2/T1", "T2_T1", r.T2_T1, "");
    put_num(o, "p02/p01", "p02_p01", r.p02_p01, "");
    put_num(o, "p02/p1", "p02_p1", r.p02_p1, "(Rayleigh pitot)");
    return SB_OK;
}

static int run_oblique(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    sb_oblique_shock r;
    int rc = sb_gas_oblique_shock_msg(a->pos[0], a->pos[1] / SB_DEG_PER_RAD, a->gamma, a->strong,
                                      &r, err, errlen);
    if (rc) return rc;
    put_num(o, "M1", "M", a->pos[0], "");
    put_num(o, "theta", "theta_deg", a->pos[1], "deg");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_str(o, "branch", "branch", a->strong ? "strong" : "weak");
    put_num(o, "beta", "beta_deg", r.beta * SB_DEG_PER_RAD, "deg");
    put_num(o, "p2/p1", "p2_p1", r.p2_p1, "");
    put_num(o, "M2", "M2", r.M2, "");
    put_num(o, "p02/p01", "p02_p01", r.p02_p01, "");
    put_num(o, "theta_max", "theta_max_deg", r.theta_max * SB_DEG_PER_RAD, "deg");
    return SB_OK;
}

static int run_thetamax(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    double tmax, bmax, tson, bson;
    int rc = sb_gas_theta_max_msg(a->pos[0], a->gamma, &tmax, &bmax, err, errlen);
    if (rc) return rc;
    if ((rc = sb_gas_theta_sonic_msg(a->pos[0], a->gamma, &tson, &bson, err, errlen))) return rc;
    put_num(o, "M1", "M", a->pos[0], "");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "theta_max", "theta_max_deg", tmax * SB_DEG_PER_RAD, "deg");
    put_num(o, "beta", "beta_deg", bmax * SB_DEG_PER_RAD, "deg (at theta_max)");
    put_num(o, "theta_sonic", "theta_sonic_deg", tson * SB_DEG_PER_RAD,
            "deg (M2 = 1, weak branch)");
    return SB_OK;
}

static int run_pm(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    double nu, mu;
    int rc = sb_gas_prandtl_meyer_msg(a->pos[0], a->gamma, &nu, err, errlen);
    if (rc) return rc;
    if ((rc = sb_gas_mach_angle_msg(a->pos[0], &mu, err, errlen))) return rc;
    put_num(o, "M", "M", a->pos[0], "");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "nu", "nu_deg", nu * SB_DEG_PER_RAD, "deg");
    put_num(o, "mu", "mu_deg", mu * SB_DEG_PER_RAD, "deg");
    return SB_OK;
}

static int run_pm_inverse(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    double M;
    int rc =
        sb_gas_prandtl_meyer_inverse_msg(a->pos[0] / SB_DEG_PER_RAD, a->gamma, &M, err, errlen);
    if (rc) return rc;
    put_num(o, "nu", "nu_deg", a->pos[0], "deg");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "M", "M", M, "");
    return SB_OK;
}

static int run_area_mach(const gas_args *a, gas_out *o, char *err, size_t errlen)
{
    double M;
    int rc = sb_gas_area_mach_inverse_msg(a->pos[0], a->gamma, a->supersonic, &M, err, errlen);
    if (rc) return rc;
    put_num(o, "A/A*", "A_Astar", a->pos[0], "");
    put_str(o, "branch", "branch", a->supersonic ? "supersonic" : "subsonic");
    put_num(o, "gamma", "gamma", a->gamma, "");
    put_num(o, "M", "M", M, "");
    return SB_OK;
}

static const gas_sub gas_subs[] = {
    {.name = "isentropic",
     .brief = "p/p0, T/T0, rho/rho0, A/A*",
     .pos_names = {"M"},
     .npos = 1,
     .synopsis = "M",
     .summary = "isentropic ratios p/p0, T/T0, rho/rho0, A/A* at Mach M >= 0",
     .run = run_isentropic},
    {.name = "normal",
     .brief = "normal shock: M2, pressure ratios",
     .pos_names = {"M"},
     .npos = 1,
     .synopsis = "M",
     .summary = "normal shock at M >= 1: M2, p2/p1, rho2/rho1, T2/T1, p02/p01, pitot p02/p1",
     .run = run_normal},
    {.name = "oblique",
     .brief = "oblique shock: beta, p2/p1, M2",
     .pos_names = {"M", "THETA_DEG"},
     .npos = 2,
     .opts = OPT_STRONG,
     .synopsis = "M THETA_DEG [--strong]",
     .summary = "oblique shock at M >= 1, deflection 0 <= THETA <= theta_max (weak branch "
                "unless --strong)",
     .run = run_oblique},
    {.name = "thetamax",
     .brief = "maximum and sonic deflection",
     .pos_names = {"M"},
     .npos = 1,
     .synopsis = "M",
     .summary = "maximum deflection theta_max(M), its wave angle, and the sonic deflection",
     .run = run_thetamax},
    {.name = "pm",
     .brief = "Prandtl-Meyer angle and Mach angle",
     .pos_names = {"M"},
     .npos = 1,
     .synopsis = "M",
     .summary = "Prandtl-Meyer angle nu(M) and Mach angle mu at M >= 1",
     .run = run_pm},
    {.name = "pm-inverse",
     .brief = "Mach number of a Prandtl-Meyer angle",
     .pos_names = {"NU_DEG"},
     .npos = 1,
     .synopsis = "NU_DEG",
     .summary = "Mach number of Prandtl-Meyer angle 0 <= NU < nu_max",
     .run = run_pm_inverse},
    {.name = "area-mach",
     .brief = "Mach number of an area ratio",
     .pos_names = {"RATIO"},
     .npos = 1,
     .opts = OPT_BRANCH,
     .synopsis = "RATIO --subsonic|--supersonic",
     .summary = "Mach number at area ratio A/A* = RATIO >= 1 on the chosen branch",
     .run = run_area_mach},
};
#define GAS_NSUBS (sizeof gas_subs / sizeof gas_subs[0])

/* ---- usage ---- */

static void usage_all(FILE *f)
{
    fprintf(f, "usage: sabot gas SUBCOMMAND ARGS... [--gamma G] [--json]\n"
               "\n"
               "Compressible-flow calculator for a calorically perfect gas (NACA Report 1135\n"
               "relations). Angles are in degrees.\n"
               "\n"
               "subcommands:\n");
    for (size_t i = 0; i < GAS_NSUBS; i++)
        fprintf(f, "  %-10s %-30s %s\n", gas_subs[i].name, gas_subs[i].synopsis, gas_subs[i].brief);
    fprintf(f, "\n"
               "options (anywhere after the subcommand):\n"
               "  --gamma G   ratio of specific heats, G > 1 (default 1.4)\n"
               "  --json      print one JSON object instead of the table\n"
               "  --help      describe the subcommand\n");
}

static void usage_sub(FILE *f, const gas_sub *s)
{
    fprintf(f, "usage: sabot gas %s %s [--gamma G] [--json]\n\n%s.\n", s->name, s->synopsis,
            s->summary);
    fprintf(f, "\noptions:\n");
    if (s->opts & OPT_STRONG)
        fprintf(f,
                "  --strong      the strong-shock branch (subsonic M2) instead of the weak one\n");
    if (s->opts & OPT_BRANCH)
        fprintf(f, "  --subsonic    the subsonic branch (M < 1)\n"
                   "  --supersonic  the supersonic branch (M > 1)\n");
    fprintf(f, "  --gamma G     ratio of specific heats, G > 1 (default 1.4)\n"
               "  --json        print one JSON object instead of the table\n"
               "  --help        this text\n");
}

static const char *allowed_opts(const gas_sub *s)
{
    if (s->opts & OPT_STRONG) return "--strong, --gamma G, --json, --help";
    if (s->opts & OPT_BRANCH) return "--subsonic, --supersonic, --gamma G, --json, --help";
    return "--gamma G, --json, --help";
}

/* ---- parsing ---- */

/* An argument is an option when it starts with '-' and is not a negative number. */
static int is_option(const char *a)
{
    return a[0] == '-' && a[1] != '\0' && !isdigit((unsigned char)a[1]) && a[1] != '.';
}

static int is_help(const char *a)
{
    return !strcmp(a, "--help") || !strcmp(a, "-h");
}

static int parse_gamma(const gas_sub *s, const char *v, gas_args *a)
{
    if (!v) {
        fprintf(stderr, "sabot gas %s: --gamma needs a value (allowed: a number > 1, e.g. 1.4)\n",
                s->name);
        return 2;
    }
    if (sb_cli_parse_double(v, &a->gamma)) {
        fprintf(stderr,
                "sabot gas %s: --gamma '%s' is not a number (allowed: a finite number > 1, e.g. "
                "1.4)\n",
                s->name, v);
        return 2;
    }
    return 0;
}

/* Fills a from argv[1..]; prints one line on stderr and returns 2 on bad usage. */
static int parse_args(const gas_sub *s, int argc, char **argv, gas_args *a)
{
    int npos = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (is_option(arg)) {
            if (!strcmp(arg, "--json")) {
                a->json = 1;
            } else if (!strcmp(arg, "--gamma")) {
                if (parse_gamma(s, i + 1 < argc ? argv[i + 1] : NULL, a)) return 2;
                i++;
            } else if (!strncmp(arg, "--gamma=", 8)) {
                if (parse_gamma(s, arg + 8, a)) return 2;
            } else if ((s->opts & OPT_STRONG) && !strcmp(arg, "--strong")) {
                a->strong = 1;
            } else if ((s->opts & OPT_BRANCH) && !strcmp(arg, "--subsonic")) {
                a->subsonic = 1;
            } else if ((s->opts & OPT_BRANCH) && !strcmp(arg, "--supersonic")) {
                a->supersonic = 1;
            } else {
                fprintf(stderr, "sabot gas %s: unknown option '%s' (allowed: %s)\n", s->name, arg,
                        allowed_opts(s));
                return 2;
            }
            continue;
        }
        if (npos >= s->npos) {
            fprintf(stderr, "sabot gas %s: unexpected argument '%s' (usage: sabot gas %s %s)\n",
                    s->name, arg, s->name, s->synopsis);
            return 2;
        }
        if (sb_cli_parse_double(arg, &a->pos[npos])) {
            fprintf(stderr,
                    "sabot gas %s: %s '%s' is not a number (allowed: a finite number, e.g. 2.5)\n",
                    s->name, s->pos_names[npos], arg);
            return 2;
        }
        npos++;
    }
    if (npos < s->npos) {
        fprintf(stderr, "sabot gas %s: missing %s (usage: sabot gas %s %s [--gamma G] [--json])\n",
                s->name, s->pos_names[npos], s->name, s->synopsis);
        return 2;
    }
    if ((s->opts & OPT_BRANCH) && a->subsonic == a->supersonic) {
        fprintf(stderr, "sabot gas %s: %s (allowed: exactly one of --subsonic, --supersonic)\n",
                s->name, a->subsonic ? "both branches given" : "no branch given");
        return 2;
    }
    return 0;
}

/* ---- output ---- */

static void print_table(const gas_out *o)
{
    for (int i = 0; i < o->n; i++) {
        const gas_field *f = &o->f[i];
        if (f->sval)
            printf("%-12s %12s", f->label, f->sval);
        else
            printf("%-12s %12.6g", f->label, f->val);
        printf(f->unit[0] ? " %s\n" : "%s\n", f->unit);
    }
}

static int print_json(const gas_sub *s, const gas_out *o)
{
    json_t *obj = json_object();
    if (!obj) goto nomem;
    for (int i = 0; i < o->n; i++) {
        const gas_field *f = &o->f[i];
        /* JSON has no infinity: A/A* at M = 0 is written as null */
        json_t *v =
            f->sval ? json_string(f->sval) : (isfinite(f->val) ? json_real(f->val) : json_null());
        if (json_object_set_new(obj, f->key, v)) {
            json_decref(obj);
            goto nomem;
        }
    }
    char *text = json_dumps(obj, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
    json_decref(obj);
    if (!text) goto nomem;
    printf("%s\n", text);
    free(text);
    return 0;
nomem:
    fprintf(stderr, "sabot gas %s: out of memory writing JSON\n", s->name);
    return 1;
}

int sb_cli_gas(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "sabot gas: missing subcommand (allowed: isentropic, normal, oblique, "
                        "thetamax, pm, pm-inverse, area-mach; see sabot gas --help)\n");
        return 2;
    }
    const char *name = argv[1];
    if (is_help(name) || !strcmp(name, "help")) {
        usage_all(stdout);
        return 0;
    }
    if (!strcmp(name, "--version")) {
        printf("sabot %s\n", sb_version());
        return 0;
    }
    const gas_sub *s = NULL;
    for (size_t i = 0; i < GAS_NSUBS; i++)
        if (!strcmp(name, gas_subs[i].name)) s = &gas_subs[i];
    if (!s) {
        fprintf(stderr,
                "sabot gas: unknown subcommand '%s' (allowed: isentropic, normal, oblique, "
                "thetamax, pm, pm-inverse, area-mach; see sabot gas --help)\n",
                name);
        return 2;
    }
    for (int i = 2; i < argc; i++)
        if (is_help(argv[i])) {
            usage_sub(stdout, s);
            return 0;
        }
    gas_args a = {.gamma = SB_GAMMA_AIR};
    if (parse_args(s, argc - 1, argv + 1, &a)) return 2;
    gas_out o = {.n = 0};
    char err[GAS_ERRLEN] = "";
    if (s->run(&a, &o, err, sizeof err)) {
        fprintf(stderr, "sabot gas %s: %s\n", s->name, err);
        return 2;
    }
    if (a.json) return print_json(s, &o);
    print_table(&o);
    return 0;
}
