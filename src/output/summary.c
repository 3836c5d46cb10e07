/* summary.json, built with cJSON and written atomically.
 *
 * Numbers are printed by cJSON with enough digits to read back the same
 * double, so tests and downstream scripts get the unrounded values.
 */
#include "output/summary.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "apogee_config.h"

static cJSON *params_json(const struct item *it)
{
    cJSON *o = cJSON_CreateObject();
    const struct model_desc *m = it->model;
    for (size_t i = 0; i < m->nkeys; i++) {
        const struct param_value *v = &it->params.v[i];
        if (m->keys[i].kind == KEY_LIST)
            cJSON_AddItemToObject(o, m->keys[i].name,
                                  cJSON_CreateDoubleArray(v->list, (int)v->n));
        else if (m->keys[i].kind == KEY_CHOICE)
        {
            char word[KEY_WORD_MAX];
            cJSON_AddStringToObject(o, m->keys[i].name,
                                    key_choice(&m->keys[i], (int)v->x, word));
        }
        else
            cJSON_AddNumberToObject(o, m->keys[i].name, v->x);
    }
    return o;
}

static cJSON *item_json(const struct item_result *r)
{
    const struct item *it = r->item;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", it->name);
    cJSON_AddStringToObject(o, "kind", it->kind == ITEM_FIGURE ? "figure" : "animation");
    cJSON_AddNumberToObject(o, "task", it->model->task);
    cJSON_AddStringToObject(o, "model", it->model->name);
    cJSON *files = cJSON_AddArrayToObject(o, "files");
    cJSON_AddItemToArray(files, cJSON_CreateString(r->file));
    if (r->video)
        cJSON_AddItemToArray(files, cJSON_CreateString(r->video));
    if (it->kind == ITEM_ANIMATION) {
        cJSON_AddNumberToObject(o, "frames", it->frames);
        cJSON_AddNumberToObject(o, "fps", it->fps);
    }
    cJSON_AddItemToObject(o, "params", params_json(it));
    cJSON *q = cJSON_AddObjectToObject(o, "quantities");
    for (size_t i = 0; i < r->quantities.v.n; i++) {
        const struct quantity *e = &r->quantities.v.v[i];
        if (e->kind == Q_NUMBER) {
            cJSON_AddNumberToObject(q, e->name, e->value);
        } else if (e->kind == Q_LIST) {
            cJSON_AddItemToObject(q, e->name, cJSON_CreateDoubleArray(e->list, (int)e->n));
        } else {
            cJSON *list = cJSON_AddArrayToObject(q, e->name);
            for (size_t k = 0; k < e->n; k++) {
                cJSON *rec = cJSON_CreateObject();
                for (int f = 0; f < e->records[k].n; f++)
                    cJSON_AddNumberToObject(rec, e->records[k].names[f],
                                            e->records[k].values[f]);
                cJSON_AddItemToArray(list, rec);
            }
        }
    }
    cJSON *panels = cJSON_AddArrayToObject(o, "panels");
    for (size_t i = 0; i < r->report.panels.n; i++) {
        const struct fig_panel *p = &r->report.panels.v[i];
        cJSON *pj = cJSON_CreateObject();
        double x[2] = {p->x0, p->x1}, y[2] = {p->y0, p->y1};
        int px[4] = {p->left, p->top, p->right, p->bottom};
        cJSON_AddItemToObject(pj, "x", cJSON_CreateDoubleArray(x, 2));
        cJSON_AddItemToObject(pj, "y", cJSON_CreateDoubleArray(y, 2));
        cJSON_AddItemToObject(pj, "plot_px", cJSON_CreateIntArray(px, 4));
        if (p->has_legend)
            cJSON_AddItemToObject(pj, "legend_px", cJSON_CreateIntArray(p->legend_px, 4));
        cJSON_AddItemToArray(panels, pj);
    }
    cJSON *legend = cJSON_AddArrayToObject(o, "legend");
    for (size_t i = 0; i < r->report.legend.n; i++)
        cJSON_AddItemToArray(legend, cJSON_CreateString(r->report.legend.v[i]));
    cJSON *series = cJSON_AddArrayToObject(o, "series");
    for (size_t i = 0; i < r->report.series.n; i++) {
        const struct fig_series *s = &r->report.series.v[i];
        cJSON *sj = cJSON_CreateObject();
        cJSON_AddStringToObject(sj, "label", s->name);
        cJSON_AddNumberToObject(sj, "panel", s->panel);
        cJSON_AddNumberToObject(sj, "points", (double)s->points);
        cJSON_AddNumberToObject(sj, "kept", (double)s->kept);
        cJSON_AddNumberToObject(sj, "max_dev_px", s->max_dev_px);
        cJSON_AddItemToArray(series, sj);
    }
    return o;
}

int summary_write(const char *dir, const struct scene *s, const struct item_result *res,
                  size_t n, struct ap_err *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "version", APOGEE_VERSION);
    cJSON_AddStringToObject(root, "scene", s->path);
    cJSON *items = cJSON_AddArrayToObject(root, "items");
    for (size_t i = 0; i < n; i++)
        cJSON_AddItemToArray(items, item_json(&res[i]));
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text)
        return ap_fail(err, "%s/summary.json: out of memory", dir);

    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    snprintf(tmp, sizeof tmp, "%s/.summary.json.tmp-%ld", dir, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    int rc = -1;
    if (f) {
        size_t len = strlen(text);
        int ok = fwrite(text, 1, len, f) == len && fputc('\n', f) != EOF;
        ok = (fclose(f) == 0) && ok;
        if (ok && rename(tmp, path) == 0)
            rc = 0;
        else
            ap_fail(err, "%s: cannot write: %s", path, strerror(errno));
        if (rc)
            unlink(tmp);
    } else {
        ap_fail(err, "%s: cannot create: %s", path, strerror(errno));
    }
    free(text);
    return rc;
}
