/*
 * The compiled core of the learner's table passes (skinnerlab.subjects.skinnerbot.tables).
 *
 * Each function does what its Python twin in tables.py does, with the same operations in the same
 * order: the same conjunctions found in the same order, the same integer counts, and the same
 * IEEE double operations (one division, one product, sums left to right), so that a run is bit
 * for bit the same with or without this module (docs/model.md, "Speed"). Compiled with
 * -ffp-contract=off so that no compiler fuses a product and a sum.
 *
 * Counts are Python ints held in dicts (Counters), incremented exactly whatever their size; where a
 * count is read into C arithmetic, one beyond 2**31 (or a sum beyond 2**53) raises OverflowError
 * before anything is changed, and tables.py then uses the Python.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <string.h>

#define LIMIT (1LL << 31)
#define EXACT (1LL << 53)

/* The int at mapping[key], 0 when the key is absent (a Counter's reading); -1 and an error set on failure. */
static int value_of(PyObject *mapping, PyObject *key, long long *out)
{
    PyObject *found = PyDict_GetItemWithError(mapping, key); /* borrowed */
    if (found == NULL) {
        if (PyErr_Occurred()) {
            return -1;
        }
        *out = 0;
        return 0;
    }
    long long value = PyLong_AsLongLong(found);
    if (value == -1 && PyErr_Occurred()) {
        return -1;
    }
    if (value > LIMIT || value < -LIMIT) {
        PyErr_SetString(PyExc_OverflowError, "a count beyond what the compiled tables take exactly");
        return -1;
    }
    *out = value;
    return 0;
}

/* counter[key] += 1, as Counter.update does (exact for any int). */
static int increment(PyObject *counter, PyObject *key, PyObject *one)
{
    PyObject *found = PyDict_GetItemWithError(counter, key); /* borrowed */
    if (found == NULL && PyErr_Occurred()) {
        return -1;
    }
    PyObject *next = found == NULL ? Py_NewRef(one) : PyNumber_Add(found, one);
    if (next == NULL) {
        return -1;
    }
    int failed = PyDict_SetItem(counter, key, next);
    Py_DECREF(next);
    return failed;
}

static int check_dicts(PyObject *const *args, Py_ssize_t from, Py_ssize_t to)
{
    for (Py_ssize_t i = from; i < to; i++) {
        if (!PyDict_Check(args[i])) {
            PyErr_Format(PyExc_TypeError, "argument %zd must be a dict", i + 1);
            return -1;
        }
    }
    return 0;
}

/* The checks each function makes of its arguments: how many, a list at `list_at` (none if -1), and
   dicts at `dicts_from` up to `dicts_to`; -1 and a TypeError when one fails. */
static int check_arguments(const char *name, PyObject *const *args, Py_ssize_t nargs, Py_ssize_t expected,
                           Py_ssize_t list_at, Py_ssize_t dicts_from, Py_ssize_t dicts_to)
{
    if (nargs != expected) {
        PyErr_Format(PyExc_TypeError, "%s takes %zd arguments", name, expected);
        return -1;
    }
    if (list_at >= 0 && !PyList_Check(args[list_at])) {
        PyErr_Format(PyExc_TypeError, "%s: argument %zd must be a list", name, list_at + 1);
        return -1;
    }
    return check_dicts(args, dicts_from, dicts_to);
}

PyDoc_STRVAR(count_larger_doc,
             "count_larger(terms, index, rests, term_ids, counts) -> list\n\n"
             "The conjunctions of index[term] for each term of `terms` whose other terms all held, in "
             "that order; each is counted once in `counts`. rests[term] holds, in step with index[term], "
             "each conjunction's other terms as their numbers in `term_ids` (uint32, native order).");

/* Whether every term numbered in `rest` (uint32s) is marked in `held` (words of bits). */
static int all_held(const char *rest, Py_ssize_t length, const uint64_t *held, size_t words)
{
    for (Py_ssize_t at = 0; at + 4 <= length; at += 4) {
        uint32_t id;
        memcpy(&id, rest + at, 4);
        if ((size_t)(id >> 6) >= words || !((held[id >> 6] >> (id & 63)) & 1)) {
            return 0;
        }
    }
    return 1;
}

static PyObject *count_larger(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("count_larger", args, nargs, 5, -1, 1, 5) < 0) {
        return NULL;
    }
    PyObject *terms = args[0], *index = args[1], *rests = args[2], *term_ids = args[3], *counts = args[4];
    if (!PyAnySet_Check(terms)) {
        PyErr_SetString(PyExc_TypeError, "terms must be a set");
        return NULL;
    }
    /* the terms that held, as bits by their numbers */
    size_t words = (size_t)PyDict_GET_SIZE(term_ids) / 64 + 1;
    uint64_t on_stack[32];
    uint64_t *held = words <= 32 ? on_stack : PyMem_Calloc(words, sizeof(uint64_t));
    if (held == NULL) {
        return PyErr_NoMemory();
    }
    memset(held, 0, words * sizeof(uint64_t));
    PyObject *found = NULL, *term;
    PyObject *iterator = PyObject_GetIter(terms);
    if (iterator == NULL) {
        goto failed;
    }
    while ((term = PyIter_Next(iterator)) != NULL) {
        PyObject *number = PyDict_GetItemWithError(term_ids, term); /* borrowed */
        Py_DECREF(term);
        if (number == NULL) {
            if (PyErr_Occurred()) {
                goto failed;
            }
            continue; /* in no conjunction's rest */
        }
        Py_ssize_t id = PyLong_AsSsize_t(number);
        if (id < 0 || (size_t)(id >> 6) >= words) {
            if (!PyErr_Occurred()) {
                PyErr_SetString(PyExc_ValueError, "a term's number is out of range");
            }
            goto failed;
        }
        held[id >> 6] |= (uint64_t)1 << (id & 63);
    }
    if (PyErr_Occurred()) {
        goto failed;
    }
    Py_DECREF(iterator);
    found = PyList_New(0);
    iterator = found == NULL ? NULL : PyObject_GetIter(terms);
    if (iterator == NULL) {
        goto failed;
    }
    while ((term = PyIter_Next(iterator)) != NULL) {
        PyObject *bucket = PyDict_GetItemWithError(index, term); /* borrowed */
        PyObject *rest = bucket == NULL ? NULL : PyDict_GetItemWithError(rests, term);
        Py_DECREF(term); /* the set holds it, and nothing here changes the set */
        if (bucket == NULL || rest == NULL) {
            if (PyErr_Occurred()) {
                goto failed;
            }
            if (bucket != NULL) {
                PyErr_SetString(PyExc_ValueError, "a bucket of the index has no rests");
                goto failed;
            }
            continue;
        }
        if (!PyList_Check(bucket) || !PyList_Check(rest) || PyList_GET_SIZE(bucket) != PyList_GET_SIZE(rest)) {
            PyErr_SetString(PyExc_ValueError, "a bucket and its rests must be lists of one length");
            goto failed;
        }
        Py_ssize_t size = PyList_GET_SIZE(bucket);
        for (Py_ssize_t i = 0; i < size; i++) {
            PyObject *others = PyList_GET_ITEM(rest, i);
            if (!PyBytes_Check(others) || PyBytes_GET_SIZE(others) % 4 != 0) {
                PyErr_SetString(PyExc_TypeError, "a rest must be bytes of uint32 term numbers");
                goto failed;
            }
            if (all_held(PyBytes_AS_STRING(others), PyBytes_GET_SIZE(others), held, words) &&
                PyList_Append(found, PyList_GET_ITEM(bucket, i)) < 0) {
                goto failed;
            }
        }
    }
    if (PyErr_Occurred()) {
        goto failed;
    }
    Py_CLEAR(iterator);
    PyObject *one = PyLong_FromLong(1);
    if (one == NULL) {
        goto failed;
    }
    Py_ssize_t size = PyList_GET_SIZE(found);
    for (Py_ssize_t i = 0; i < size; i++) {
        if (increment(counts, PyList_GET_ITEM(found, i), one) < 0) {
            Py_DECREF(one);
            goto failed;
        }
    }
    Py_DECREF(one);
    if (held != on_stack) {
        PyMem_Free(held);
    }
    return found;
failed:
    Py_XDECREF(iterator);
    Py_XDECREF(found);
    if (held != on_stack) {
        PyMem_Free(held);
    }
    return NULL;
}

PyDoc_STRVAR(count_members_doc,
             "count_members(counter, items, members) -> None\n\n"
             "counter[item] += 1 for each of the list `items` that is in the set `members`, in order.");

static PyObject *count_members(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("count_members", args, nargs, 3, 1, 0, 1) < 0) {
        return NULL;
    }
    PyObject *counter = args[0], *items = args[1], *members = args[2];
    if (!PyAnySet_Check(members)) {
        PyErr_SetString(PyExc_TypeError, "members must be a set");
        return NULL;
    }
    PyObject *one = PyLong_FromLong(1);
    if (one == NULL) {
        return NULL;
    }
    Py_ssize_t size = PyList_GET_SIZE(items);
    for (Py_ssize_t i = 0; i < size; i++) {
        PyObject *item = PyList_GET_ITEM(items, i);
        int member = PySet_Contains(members, item);
        if (member < 0 || (member && increment(counter, item, one) < 0)) {
            Py_DECREF(one);
            return NULL;
        }
    }
    Py_DECREF(one);
    Py_RETURN_NONE;
}

/* r and n - baseline of one conjunction; -1 and an error set on failure. */
static int reward_and_samples(PyObject *c, PyObject *counts, PyObject *baseline, PyObject *rewarded, long long *r,
                              long long *n)
{
    long long count, since;
    if (value_of(rewarded, c, r) < 0 || value_of(counts, c, &count) < 0 || value_of(baseline, c, &since) < 0) {
        return -1;
    }
    *n = count - since;
    return 0;
}

PyDoc_STRVAR(table_sums_doc,
             "table_sums(conjunctions, counts, baseline, rewarded) -> list\n\n"
             "[sum of rates, sum of squared rates, sum of reward counts, sum of squared counts] over the "
             "conjunctions ever rewarded, in the iterable's order; a rate is r / (counts - baseline).");

static PyObject *table_sums(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("table_sums", args, nargs, 4, -1, 1, 4) < 0) {
        return NULL;
    }
    PyObject *counts = args[1], *baseline = args[2], *rewarded = args[3];
    PyObject *iterator = PyObject_GetIter(args[0]);
    if (iterator == NULL) {
        return NULL;
    }
    double rates = 0.0, squares = 0.0;
    long long total = 0, total_squares = 0;
    PyObject *c;
    while ((c = PyIter_Next(iterator)) != NULL) {
        long long r, count = 0, since = 0;
        int failed = value_of(rewarded, c, &r);
        if (failed == 0 && r != 0) { /* one never rewarded adds nothing: its samples are not read */
            failed = value_of(counts, c, &count) < 0 || value_of(baseline, c, &since) < 0 ? -1 : 0;
        }
        long long n = count - since;
        Py_DECREF(c);
        if (failed < 0) {
            Py_DECREF(iterator);
            return NULL;
        }
        if (r == 0) {
            continue;
        }
        if (n == 0) {
            Py_DECREF(iterator);
            PyErr_SetString(PyExc_ZeroDivisionError, "division by zero");
            return NULL;
        }
        double rate = (double)r / (double)n;
        rates += rate;
        squares += rate * rate;
        total += r;
        total_squares += r * r;
        if (total_squares > EXACT) {
            Py_DECREF(iterator);
            PyErr_SetString(PyExc_OverflowError, "a sum beyond what the compiled tables take exactly");
            return NULL;
        }
    }
    Py_DECREF(iterator);
    if (PyErr_Occurred()) {
        return NULL;
    }
    return Py_BuildValue("[dddd]", rates, squares, (double)total, (double)total_squares);
}

PyDoc_STRVAR(best_doc,
             "best(conjunctions, rate_bar, reward_bar, counts, baseline, rewarded) -> list\n\n"
             "Those of the list `conjunctions` whose reward rate (0.0 if never satisfied) reaches "
             "rate_bar or whose reward count reaches reward_bar, in order.");

static PyObject *best(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("best", args, nargs, 6, 0, 3, 6) < 0) {
        return NULL;
    }
    double rate_bar = PyFloat_AsDouble(args[1]), reward_bar = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred()) {
        return NULL;
    }
    PyObject *conjunctions = args[0], *counts = args[3], *baseline = args[4], *rewarded = args[5];
    PyObject *found = PyList_New(0);
    if (found == NULL) {
        return NULL;
    }
    Py_ssize_t size = PyList_GET_SIZE(conjunctions);
    for (Py_ssize_t i = 0; i < size; i++) {
        PyObject *c = PyList_GET_ITEM(conjunctions, i);
        long long r, n;
        if (reward_and_samples(c, counts, baseline, rewarded, &r, &n) < 0) {
            Py_DECREF(found);
            return NULL;
        }
        double rate = n > 0 ? (double)r / (double)n : 0.0;
        if ((rate >= rate_bar || (double)r >= reward_bar) && PyList_Append(found, c) < 0) {
            Py_DECREF(found);
            return NULL;
        }
    }
    return found;
}

PyDoc_STRVAR(merits_doc,
             "merits(conjunctions, counts, baseline, rewarded) -> list\n\n"
             "The merit M(r, n) = r/n * max(0.2, 1 - 1.175/n) of each of the list `conjunctions`, "
             "0.0 for one never rewarded (merit.merit, Figure 2).");

static PyObject *merits(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("merits", args, nargs, 4, 0, 1, 4) < 0) {
        return NULL;
    }
    PyObject *conjunctions = args[0], *counts = args[1], *baseline = args[2], *rewarded = args[3];
    Py_ssize_t size = PyList_GET_SIZE(conjunctions);
    PyObject *scores = PyList_New(size);
    if (scores == NULL) {
        return NULL;
    }
    for (Py_ssize_t i = 0; i < size; i++) {
        long long r, n;
        if (reward_and_samples(PyList_GET_ITEM(conjunctions, i), counts, baseline, rewarded, &r, &n) < 0) {
            Py_DECREF(scores);
            return NULL;
        }
        double score = 0.0;
        if (r != 0 && n > 0) {
            double confidence = 1.0 - 1.175 / (double)n;
            score = ((double)r / (double)n) * (confidence > 0.2 ? confidence : 0.2);
        }
        PyObject *value = PyFloat_FromDouble(score);
        if (value == NULL) {
            Py_DECREF(scores);
            return NULL;
        }
        PyList_SET_ITEM(scores, i, value);
    }
    return scores;
}

static PyMethodDef methods[] = {
    {"count_larger", (PyCFunction)(void (*)(void))count_larger, METH_FASTCALL, count_larger_doc},
    {"count_members", (PyCFunction)(void (*)(void))count_members, METH_FASTCALL, count_members_doc},
    {"table_sums", (PyCFunction)(void (*)(void))table_sums, METH_FASTCALL, table_sums_doc},
    {"best", (PyCFunction)(void (*)(void))best, METH_FASTCALL, best_doc},
    {"merits", (PyCFunction)(void (*)(void))merits, METH_FASTCALL, merits_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    "skinnerlab.subjects.skinnerbot._tables",
    "The compiled core of the learner's table passes (see tables.py).",
    -1,
    methods,
};

PyMODINIT_FUNC PyInit__tables(void) { return PyModule_Create(&module); }
