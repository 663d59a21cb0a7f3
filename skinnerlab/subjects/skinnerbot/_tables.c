/*
 * The compiled core of the learner's table passes (skinnerlab.subjects.skinnerbot.tables).
 *
 * Each function does what its Python twin in tables.py does, with the same operations in the same
 * order: the same conjunctions found in the same order, the same integer counts, and the same
 * IEEE double operations (one division, one product, sums left to right), so that a run is bit
 * for bit the same with or without this module (docs/model.md, "Speed"). Compiled with
 * -ffp-contract=off so that no compiler fuses a product and a sum.
 *
 * Counts are int64 arrays (array('q')) indexed by conjunction number; a number past an array's end
 * reads 0, as in the Python. Counting past 2**63 - 1 raises OverflowError, as the arrays do; where
 * a count is read into C arithmetic, one beyond 2**31 (or a sum beyond 2**53) raises OverflowError
 * before anything is changed, and tables.py then uses the Python.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <string.h>

#define LIMIT (1LL << 31)
#define EXACT (1LL << 53)

/* An array('q') of counts as a C array: `view` holds it until released; -1 and a TypeError if it is not one. */
static int counts_of(PyObject *object, Py_buffer *view, int writable, const char *name)
{
    if (PyObject_GetBuffer(object, view, PyBUF_FORMAT | PyBUF_ND | (writable ? PyBUF_WRITABLE : 0)) < 0) {
        if (PyErr_ExceptionMatches(PyExc_TypeError)) {
            PyErr_Format(PyExc_TypeError, "%s must be an array('q') of counts, not %.100s", name, Py_TYPE(object)->tp_name);
        }
        return -1;
    }
    if (view->ndim != 1 || view->itemsize != 8 || view->format == NULL || strcmp(view->format, "q") != 0) {
        PyBuffer_Release(view);
        PyErr_Format(PyExc_TypeError, "%s must be an array('q') of counts", name);
        return -1;
    }
    return 0;
}

/* counts[number], 0 past the end. */
static inline int64_t at(const Py_buffer *counts, Py_ssize_t number)
{
    return number < counts->len / 8 ? ((const int64_t *)counts->buf)[number] : 0;
}

/* A count read into C arithmetic: -1 and an OverflowError if it is too large for it to be exact. */
static int exact(int64_t value)
{
    if (value > LIMIT || value < -LIMIT) {
        PyErr_SetString(PyExc_OverflowError, "a count beyond what the compiled tables take exactly");
        return -1;
    }
    return 0;
}

/* counts[number] += 1; -1 and an error if the number is past the end or the count would overflow. */
static inline int increment(Py_buffer *counts, Py_ssize_t number)
{
    if (number < 0 || number >= counts->len / 8) {
        PyErr_SetString(PyExc_IndexError, "a conjunction's number is past the end of its counts");
        return -1;
    }
    int64_t *count = (int64_t *)counts->buf + number;
    if (*count == INT64_MAX) {
        PyErr_SetString(PyExc_OverflowError, "a count past 2**63 - 1");
        return -1;
    }
    *count += 1;
    return 0;
}

/* The number at mapping[key], a KeyError if it has none; -1 and an error set on failure. */
static Py_ssize_t number_of(PyObject *numbers, PyObject *key)
{
    PyObject *found = PyDict_GetItemWithError(numbers, key); /* borrowed */
    if (found == NULL) {
        if (!PyErr_Occurred()) {
            PyErr_SetObject(PyExc_KeyError, key);
        }
        return -1;
    }
    Py_ssize_t number = PyLong_AsSsize_t(found);
    if (number < 0 && !PyErr_Occurred()) {
        PyErr_SetString(PyExc_ValueError, "a conjunction's number is negative");
    }
    return number < 0 ? -1 : number;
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
    for (Py_ssize_t i = dicts_from; i < dicts_to; i++) {
        if (!PyDict_Check(args[i])) {
            PyErr_Format(PyExc_TypeError, "%s: argument %zd must be a dict", name, i + 1);
            return -1;
        }
    }
    return 0;
}

/* A growing list of uint32 numbers, kept in C until it becomes bytes. */
typedef struct {
    uint32_t *items;
    Py_ssize_t size, capacity;
    uint32_t on_stack[256];
} Numbers;

/* Doubles the room of `numbers` (the slow path of append_number); -1 and MemoryError on failure. */
static int widen(Numbers *numbers)
{
    Py_ssize_t capacity = numbers->capacity * 2;
    uint32_t *grown = numbers->items == numbers->on_stack ? PyMem_Malloc(capacity * sizeof(uint32_t))
                                                          : PyMem_Realloc(numbers->items, capacity * sizeof(uint32_t));
    if (grown == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    if (numbers->items == numbers->on_stack) {
        memcpy(grown, numbers->on_stack, numbers->size * sizeof(uint32_t));
    }
    numbers->items = grown;
    numbers->capacity = capacity;
    return 0;
}

static inline int append_number(Numbers *numbers, Py_ssize_t number)
{
    if (number > UINT32_MAX) {
        PyErr_SetString(PyExc_OverflowError, "a conjunction's number past 2**32 - 1");
        return -1;
    }
    if (numbers->size == numbers->capacity && widen(numbers) < 0) {
        return -1;
    }
    numbers->items[numbers->size++] = (uint32_t)number;
    return 0;
}

/* The uint32 numbers of `object`, which must be bytes of them: where they are and how many; -1
   and a TypeError naming `name` if it is not. */
static int numbers_in(PyObject *object, const char *name, const char **items, Py_ssize_t *size)
{
    if (!PyBytes_Check(object) || PyBytes_GET_SIZE(object) % 4 != 0) {
        PyErr_Format(PyExc_TypeError, "%s must be bytes of uint32 numbers", name);
        return -1;
    }
    *items = PyBytes_AS_STRING(object);
    *size = PyBytes_GET_SIZE(object) / 4;
    return 0;
}

/* An empty list of numbers, the first 256 of them on the stack. */
static inline void numbers_init(Numbers *numbers)
{
    numbers->items = numbers->on_stack;
    numbers->size = 0;
    numbers->capacity = 256;
}

/* Frees what a list of numbers took beyond the stack, and empties it. */
static inline void numbers_release(Numbers *numbers)
{
    if (numbers->items != numbers->on_stack) {
        PyMem_Free(numbers->items);
    }
    numbers_init(numbers);
}

/* The numbers gathered in C, as bytes of uint32s (and the gathering freed): NULL and an error set on failure. */
static PyObject *numbers_as_bytes(Numbers *numbers)
{
    PyObject *bytes = PyBytes_FromStringAndSize((const char *)numbers->items, numbers->size * 4);
    numbers_release(numbers);
    return bytes;
}

/* The numbers as bytes, or NULL (an error set) if the gathering `failed`; freed either way. */
static PyObject *numbers_result(Numbers *numbers, int failed)
{
    if (failed) {
        numbers_release(numbers);
        return NULL;
    }
    return numbers_as_bytes(numbers);
}

PyDoc_STRVAR(count_satisfied_doc,
             "count_satisfied(terms, singles, buckets, term_ids, numbers, counts) -> bytes\n\n"
             "Count one step at which exactly the set `terms` held, in the array('q') `counts`: number 0 "
             "(the null conjunction), each of the list `singles` (by its number in `numbers`), and each "
             "conjunction of buckets[term], for each term of `terms`, whose other terms all held. Returns "
             "the numbers counted, in that order, as uint32s (native order). A bucket is a bytearray of "
             "uint32 records, one for each conjunction indexed under the term: its number, how many other "
             "terms it has, and their numbers in `term_ids`.");

/* The uint32 at `bytes` (read whole, wherever it is aligned). */
static inline uint32_t word_at(const char *bytes)
{
    uint32_t word;
    memcpy(&word, bytes, 4);
    return word;
}

/* Whether every term numbered in `ids` (`size` uint32s) is marked in `held`, bits by number up to `limit`. */
static inline int all_held(const char *ids, uint32_t size, const uint64_t *held, uint64_t limit)
{
    for (uint32_t at = 0; at < size; at++) {
        uint32_t id = word_at(ids + 4 * (size_t)at);
        if (id >= limit || !((held[id >> 6] >> (id & 63)) & 1)) {
            return 0;
        }
    }
    return 1;
}

/* Marks in `held` the number in `term_ids` of each of `terms`; -1 and an error set on failure. */
static int mark_held(PyObject *terms, PyObject *term_ids, uint64_t *held, size_t words)
{
    PyObject *term, *iterator = PyObject_GetIter(terms);
    if (iterator == NULL) {
        return -1;
    }
    while ((term = PyIter_Next(iterator)) != NULL) {
        PyObject *number = PyDict_GetItemWithError(term_ids, term); /* borrowed */
        Py_DECREF(term);
        if (number == NULL) {
            if (PyErr_Occurred()) {
                break;
            }
            continue; /* in no conjunction's rest */
        }
        Py_ssize_t id = PyLong_AsSsize_t(number);
        if (id < 0 || (size_t)(id >> 6) >= words) {
            if (!PyErr_Occurred()) {
                PyErr_SetString(PyExc_ValueError, "a term's number is out of range");
            }
            break;
        }
        held[id >> 6] |= (uint64_t)1 << (id & 63);
    }
    Py_DECREF(iterator);
    return PyErr_Occurred() ? -1 : 0;
}

/* Counts each conjunction of one bucket (`size` bytes of records) whose other terms all held, noting
   its number; -1 and an error set on failure. The records are read in place: nothing here runs
   Python code, so the bytearray cannot change under the loop. */
static int count_bucket(const char *records, Py_ssize_t size, const uint64_t *held, size_t words,
                        Py_buffer *counts, Numbers *satisfied)
{
    if (size % 4 != 0) {
        PyErr_SetString(PyExc_ValueError, "a bucket must be whole uint32 records");
        return -1;
    }
    const uint64_t limit = (uint64_t)words * 64;
    const char *end = records + size;
    while (records < end) {
        Py_ssize_t left = (end - records) / 4; /* uint32s left, this record's included */
        uint32_t others = left < 2 ? 0 : word_at(records + 4);
        if (left < 2 || (Py_ssize_t)others > left - 2) {
            PyErr_SetString(PyExc_ValueError, "a bucket's record runs past its end");
            return -1;
        }
        if (all_held(records + 8, others, held, limit)) {
            uint32_t number = word_at(records);
            if (increment(counts, number) < 0 || append_number(satisfied, number) < 0) {
                return -1;
            }
        }
        records += 4 * (2 + (size_t)others);
    }
    return 0;
}

/* Counts the conjunctions of buckets[term], for each of `terms`, whose other terms all held; -1
   and an error set on failure. */
static int count_larger(PyObject *terms, PyObject *buckets, const uint64_t *held, size_t words, Py_buffer *counts,
                        Numbers *satisfied)
{
    PyObject *term, *iterator = PyObject_GetIter(terms);
    if (iterator == NULL) {
        return -1;
    }
    while ((term = PyIter_Next(iterator)) != NULL) {
        PyObject *bucket = PyDict_GetItemWithError(buckets, term); /* borrowed */
        Py_DECREF(term); /* the set holds it, and nothing here changes the set */
        if (bucket == NULL) {
            if (PyErr_Occurred()) {
                break;
            }
            continue;
        }
        if (!PyByteArray_Check(bucket)) {
            PyErr_SetString(PyExc_TypeError, "a bucket must be a bytearray of uint32 records");
            break;
        }
        if (count_bucket(PyByteArray_AS_STRING(bucket), PyByteArray_GET_SIZE(bucket), held, words, counts,
                         satisfied) < 0) {
            break;
        }
    }
    Py_DECREF(iterator);
    return PyErr_Occurred() ? -1 : 0;
}

static PyObject *count_satisfied(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("count_satisfied", args, nargs, 6, 1, 2, 5) < 0) {
        return NULL;
    }
    PyObject *terms = args[0], *singles = args[1], *buckets = args[2], *term_ids = args[3], *numbers = args[4];
    if (!PyAnySet_Check(terms)) {
        PyErr_SetString(PyExc_TypeError, "terms must be a set");
        return NULL;
    }
    Py_buffer counts;
    if (counts_of(args[5], &counts, 1, "counts") < 0) {
        return NULL;
    }
    Numbers satisfied;
    numbers_init(&satisfied);
    PyObject *result = NULL;
    /* the terms that held, as bits by their numbers */
    size_t words = (size_t)PyDict_GET_SIZE(term_ids) / 64 + 1;
    uint64_t on_stack[32];
    uint64_t *held = words <= 32 ? on_stack : PyMem_Calloc(words, sizeof(uint64_t));
    if (held == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    memset(held, 0, words * sizeof(uint64_t));
    if (increment(&counts, 0) < 0 || append_number(&satisfied, 0) < 0) {
        goto done;
    }
    Py_ssize_t size = PyList_GET_SIZE(singles);
    for (Py_ssize_t i = 0; i < size; i++) {
        Py_ssize_t number = number_of(numbers, PyList_GET_ITEM(singles, i));
        if (number < 0 || increment(&counts, number) < 0 || append_number(&satisfied, number) < 0) {
            goto done;
        }
    }
    if (mark_held(terms, term_ids, held, words) < 0 ||
        count_larger(terms, buckets, held, words, &counts, &satisfied) < 0) {
        goto done;
    }
    result = numbers_as_bytes(&satisfied);
done:
    if (held != NULL && held != on_stack) {
        PyMem_Free(held);
    }
    numbers_release(&satisfied);
    PyBuffer_Release(&counts);
    return result;
}

/* The numbers of the sequence `excluded` (at most 8) into `left_out`: how many, or -1 and an error set. */
static Py_ssize_t excluded_numbers(PyObject *excluded, Py_ssize_t *left_out)
{
    PyObject *sequence = PySequence_Fast(excluded, "excluded must be a sequence of numbers");
    if (sequence == NULL) {
        return -1;
    }
    Py_ssize_t size = PySequence_Fast_GET_SIZE(sequence);
    if (size > 8) {
        Py_DECREF(sequence);
        PyErr_SetString(PyExc_ValueError, "a table excludes at most 8 terms");
        return -1;
    }
    for (Py_ssize_t i = 0; i < size; i++) {
        left_out[i] = PyLong_AsSsize_t(PySequence_Fast_GET_ITEM(sequence, i));
        if (left_out[i] == -1 && PyErr_Occurred()) {
            Py_DECREF(sequence);
            return -1;
        }
    }
    Py_DECREF(sequence);
    return size;
}

static inline int is_one_of(Py_ssize_t number, const Py_ssize_t *left_out, Py_ssize_t size)
{
    for (Py_ssize_t i = 0; i < size; i++) {
        if (left_out[i] == number) {
            return 1;
        }
    }
    return 0;
}

/* Appends kept[number] to the list `found`; -1 and an error set if there is none, or on failure. */
static int append_kept(PyObject *found, PyObject *kept, uint32_t number)
{
    if ((Py_ssize_t)number >= PyList_GET_SIZE(kept)) {
        PyErr_SetString(PyExc_IndexError, "a conjunction's number is past the end of those kept");
        return -1;
    }
    return PyList_Append(found, PyList_GET_ITEM(kept, number));
}

/* The conjunctions of one reinforcer's table among those of a count: `satisfied` (uint32 numbers,
   as count_satisfied returns them: null, singles, larger), of which the `singles` after the null
   one are one-term conjunctions, in the table unless excluded, and the rest larger ones, in it
   where `own` is non-zero at their number. */
typedef struct {
    const char *satisfied;
    Py_ssize_t size, singles, excluded_size;
    Py_ssize_t left_out[8];
    Py_buffer own;
} Selection;

/* The selection from arguments (satisfied, singles, excluded, own); -1 and an error set on failure. */
static int selection_of(PyObject *const *args, Selection *selection)
{
    if (numbers_in(args[0], "satisfied", &selection->satisfied, &selection->size) < 0) {
        return -1;
    }
    selection->singles = PyLong_AsSsize_t(args[1]);
    if (selection->singles == -1 && PyErr_Occurred()) {
        return -1;
    }
    selection->excluded_size = excluded_numbers(args[2], selection->left_out);
    if (selection->excluded_size < 0) {
        return -1;
    }
    return PyObject_GetBuffer(args[3], &selection->own, PyBUF_SIMPLE);
}

/* The number at place `at` (from 1) of the selection's count, and whether it is in the table. */
static int selected(const Selection *selection, Py_ssize_t at, uint32_t *number)
{
    memcpy(number, selection->satisfied + 4 * at, 4);
    if (at <= selection->singles) {
        return !is_one_of(*number, selection->left_out, selection->excluded_size);
    }
    return (Py_ssize_t)*number < selection->own.len && ((const char *)selection->own.buf)[*number] != 0;
}

PyDoc_STRVAR(count_rewarded_doc,
             "count_rewarded(rewarded, satisfied, singles, excluded, own) -> None\n\n"
             "One more in the array('q') `rewarded` at number 0 and at each number of `satisfied` "
             "(uint32 bytes, as count_satisfied returns) in the table: the first `singles` after the null "
             "conjunction's unless one of the sequence `excluded`, the rest where the bytes `own` are "
             "non-zero at that number.");

static PyObject *count_rewarded(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("count_rewarded", args, nargs, 5, -1, 0, 0) < 0) {
        return NULL;
    }
    Selection selection;
    if (selection_of(args + 1, &selection) < 0) {
        return NULL;
    }
    Py_buffer rewarded;
    if (counts_of(args[0], &rewarded, 1, "rewarded") < 0) {
        PyBuffer_Release(&selection.own);
        return NULL;
    }
    int failed = increment(&rewarded, 0);
    for (Py_ssize_t at = 1; at < selection.size && !failed; at++) {
        uint32_t number;
        failed = selected(&selection, at, &number) ? increment(&rewarded, number) : 0;
    }
    PyBuffer_Release(&selection.own);
    PyBuffer_Release(&rewarded);
    if (failed) {
        return NULL;
    }
    Py_RETURN_NONE;
}

PyDoc_STRVAR(table_numbers_doc,
             "table_numbers(satisfied, singles, excluded, own) -> bytes\n\n"
             "0 (the null conjunction's number), then each number of `satisfied` in the table, as "
             "count_rewarded selects them, in order, as uint32s.");

static PyObject *table_numbers(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("table_numbers", args, nargs, 4, -1, 0, 0) < 0) {
        return NULL;
    }
    Selection selection;
    if (selection_of(args, &selection) < 0) {
        return NULL;
    }
    Numbers found;
    numbers_init(&found);
    int failed = append_number(&found, 0);
    for (Py_ssize_t at = 1; at < selection.size && !failed; at++) {
        uint32_t number;
        failed = selected(&selection, at, &number) ? append_number(&found, number) : 0;
    }
    PyBuffer_Release(&selection.own);
    return numbers_result(&found, failed);
}

PyDoc_STRVAR(flagged_doc,
             "flagged(satisfied, flags, kept) -> list\n\n"
             "kept[number] for each number of `satisfied` (uint32 bytes) where the bytes `flags` are "
             "non-zero, in order.");

static PyObject *flagged(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("flagged", args, nargs, 3, 2, 0, 0) < 0) {
        return NULL;
    }
    const char *satisfied;
    Py_ssize_t size;
    if (numbers_in(args[0], "satisfied", &satisfied, &size) < 0) {
        return NULL;
    }
    Py_buffer flags;
    if (PyObject_GetBuffer(args[1], &flags, PyBUF_SIMPLE) < 0) {
        return NULL;
    }
    const char *flag = flags.buf;
    PyObject *kept = args[2], *found = PyList_New(0);
    for (Py_ssize_t at = 0; at < size && found != NULL; at++) {
        uint32_t number;
        memcpy(&number, satisfied + 4 * at, 4);
        if ((Py_ssize_t)number >= flags.len || !flag[number]) {
            continue;
        }
        if (append_kept(found, kept, number) < 0) {
            Py_CLEAR(found);
        }
    }
    PyBuffer_Release(&flags);
    return found;
}

/* The counts a reader reads: satisfied, baseline, reward; released together. */
typedef struct {
    Py_buffer counts, baseline, rewarded;
} Table;

static int table_of(PyObject *const *args, Table *table)
{
    if (counts_of(args[0], &table->counts, 0, "counts") < 0) {
        return -1;
    }
    if (counts_of(args[1], &table->baseline, 0, "baseline") < 0) {
        PyBuffer_Release(&table->counts);
        return -1;
    }
    if (counts_of(args[2], &table->rewarded, 0, "rewarded") < 0) {
        PyBuffer_Release(&table->counts);
        PyBuffer_Release(&table->baseline);
        return -1;
    }
    return 0;
}

static void release(Table *table)
{
    PyBuffer_Release(&table->counts);
    PyBuffer_Release(&table->baseline);
    PyBuffer_Release(&table->rewarded);
}

/* The reward count r at `number`, and (if `samples`) n = counts - baseline there; -1 and an error
   set on failure: a number past the counts' end, a count too large for exact arithmetic. */
static int reading(const Table *table, Py_ssize_t number, int samples, int64_t *r, int64_t *n)
{
    *r = at(&table->rewarded, number);
    *n = 0;
    if (exact(*r) < 0) {
        return -1;
    }
    if (!samples) {
        return 0;
    }
    if (number >= table->counts.len / 8) {
        PyErr_SetString(PyExc_IndexError, "a conjunction's number is past the end of its counts");
        return -1;
    }
    int64_t count = ((const int64_t *)table->counts.buf)[number], since = at(&table->baseline, number);
    if (exact(count) < 0 || exact(since) < 0) {
        return -1;
    }
    *n = count - since;
    return 0;
}

PyDoc_STRVAR(table_sums_doc,
             "table_sums(flags, excluded, counts, baseline, rewarded) -> list\n\n"
             "[sum of rates, sum of squared rates, sum of reward counts, sum of squared counts] over the "
             "numbers where the bytes `flags` are non-zero, but for those in the sequence `excluded`, in "
             "ascending order; a rate is r / (counts - baseline), and one never rewarded adds nothing.");

/* The four sums of table_sums, as they are added up. */
typedef struct {
    double rates, squares;
    int64_t total, total_squares;
} Sums;

/* Adds the reward rate and count of a rewarded `number` to `sums`; -1 and an error set on failure. */
static int add_rewarded(Sums *sums, const Table *table, Py_ssize_t number)
{
    int64_t r, n;
    if (reading(table, number, 1, &r, &n) < 0) {
        return -1;
    }
    if (n == 0) {
        PyErr_SetString(PyExc_ZeroDivisionError, "division by zero");
        return -1;
    }
    double rate = (double)r / (double)n;
    sums->rates += rate;
    sums->squares += rate * rate;
    sums->total += r;
    sums->total_squares += r * r;
    if (sums->total_squares > EXACT) {
        PyErr_SetString(PyExc_OverflowError, "a sum beyond what the compiled tables take exactly");
        return -1;
    }
    return 0;
}

/* Whether the bytes `flags` are non-zero at `number` (zero past their end). */
static inline int flag_at(const Py_buffer *flags, Py_ssize_t number)
{
    return number < flags->len && ((const char *)flags->buf)[number] != 0;
}

/* The reward counts' length, in numbers. */
static inline Py_ssize_t rewarded_size(const Table *table) { return table->rewarded.len / 8; }

/* The sums of the numbers where `flags` are non-zero, but for those `excluded`, and, unless `own` is
   NULL, those of the numbers where `own` is non-zero, from one scan of the reward counts (only a
   rewarded number adds anything, and none past their end is): four sums, or eight. */
static PyObject *pool_sums(PyObject *flags_object, PyObject *excluded, PyObject *own_object, PyObject *const *counts)
{
    Py_ssize_t left_out[8], excluded_size = excluded_numbers(excluded, left_out);
    if (excluded_size < 0) {
        return NULL;
    }
    Py_buffer flags, own = {.buf = NULL, .len = 0};
    if (PyObject_GetBuffer(flags_object, &flags, PyBUF_SIMPLE) < 0) {
        return NULL;
    }
    if (own_object != NULL && PyObject_GetBuffer(own_object, &own, PyBUF_SIMPLE) < 0) {
        PyBuffer_Release(&flags);
        return NULL;
    }
    Table table;
    if (table_of(counts, &table) < 0) {
        PyBuffer_Release(&flags);
        if (own_object != NULL) {
            PyBuffer_Release(&own);
        }
        return NULL;
    }
    Sums first = {0.0, 0.0, 0, 0}, second = {0.0, 0.0, 0, 0};
    const int64_t *rewards = table.rewarded.buf;
    for (Py_ssize_t number = 0, end = rewarded_size(&table); number < end; number++) {
        if (rewards[number] == 0) {
            continue;
        }
        if (flag_at(&flags, number) && !is_one_of(number, left_out, excluded_size) &&
            add_rewarded(&first, &table, number) < 0) {
            break;
        }
        if (flag_at(&own, number) && add_rewarded(&second, &table, number) < 0) {
            break;
        }
    }
    release(&table);
    PyBuffer_Release(&flags);
    if (own_object != NULL) {
        PyBuffer_Release(&own);
    }
    if (PyErr_Occurred()) {
        return NULL;
    }
    if (own_object == NULL) {
        return Py_BuildValue("[dddd]", first.rates, first.squares, (double)first.total, (double)first.total_squares);
    }
    return Py_BuildValue("[dddddddd]", first.rates, first.squares, (double)first.total, (double)first.total_squares,
                         second.rates, second.squares, (double)second.total, (double)second.total_squares);
}

static PyObject *table_sums(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("table_sums", args, nargs, 5, -1, 0, 0) < 0) {
        return NULL;
    }
    return pool_sums(args[0], args[1], NULL, args + 2);
}

PyDoc_STRVAR(sums_by_pool_doc,
             "sums_by_pool(one_term, excluded, own, counts, baseline, rewarded) -> list\n\n"
             "table_sums(one_term, excluded, counts, baseline, rewarded) followed by "
             "table_sums(own, (), counts, baseline, rewarded), eight sums from one scan: a reinforcer's "
             "one-term conjunctions, and its own (the null and larger ones), each in ascending order.");

static PyObject *sums_by_pool(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("sums_by_pool", args, nargs, 6, -1, 0, 0) < 0) {
        return NULL;
    }
    return pool_sums(args[0], args[1], args[2], args + 3);
}

PyDoc_STRVAR(best_doc,
             "best(numbers, rate_bar, reward_bar, counts, baseline, rewarded) -> bytes\n\n"
             "Those of `numbers` (uint32 bytes) whose reward rate (0.0 if never satisfied) reaches "
             "rate_bar or whose reward count reaches reward_bar, in order, as uint32s.");

static PyObject *best(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("best", args, nargs, 6, -1, 0, 0) < 0) {
        return NULL;
    }
    const char *numbers;
    Py_ssize_t size;
    if (numbers_in(args[0], "numbers", &numbers, &size) < 0) {
        return NULL;
    }
    double rate_bar = PyFloat_AsDouble(args[1]), reward_bar = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred()) {
        return NULL;
    }
    Table table;
    if (table_of(args + 3, &table) < 0) {
        return NULL;
    }
    Numbers found;
    numbers_init(&found);
    int failed = 0;
    for (Py_ssize_t i = 0; i < size && !failed; i++) {
        uint32_t number = word_at(numbers + 4 * i);
        int64_t r, n;
        if (reading(&table, number, 1, &r, &n) < 0) {
            failed = 1;
            break;
        }
        double rate = n > 0 ? (double)r / (double)n : 0.0;
        if (rate >= rate_bar || (double)r >= reward_bar) {
            failed = append_number(&found, number) < 0;
        }
    }
    release(&table);
    return numbers_result(&found, failed);
}

PyDoc_STRVAR(merits_doc,
             "merits(numbers, counts, baseline, rewarded) -> list\n\n"
             "The merit M(r, n) = r/n * max(0.2, 1 - 1.175/n) at each of `numbers` (uint32 bytes), "
             "0.0 for one never rewarded (merit.merit, Figure 2).");

static PyObject *merits(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("merits", args, nargs, 4, -1, 0, 0) < 0) {
        return NULL;
    }
    const char *numbers;
    Py_ssize_t size;
    if (numbers_in(args[0], "numbers", &numbers, &size) < 0) {
        return NULL;
    }
    Table table;
    if (table_of(args + 1, &table) < 0) {
        return NULL;
    }
    PyObject *scores = PyList_New(size);
    for (Py_ssize_t i = 0; i < size && scores != NULL; i++) {
        int64_t r, n;
        uint32_t number = word_at(numbers + 4 * i);
        if (reading(&table, number, 0, &r, &n) < 0 || (r != 0 && reading(&table, number, 1, &r, &n) < 0)) {
            Py_CLEAR(scores);
            break;
        }
        double score = 0.0;
        if (r != 0 && n > 0) {
            double confidence = 1.0 - 1.175 / (double)n;
            score = ((double)r / (double)n) * (confidence > 0.2 ? confidence : 0.2);
        }
        PyObject *value = PyFloat_FromDouble(score);
        if (value == NULL) {
            Py_CLEAR(scores);
            break;
        }
        PyList_SET_ITEM(scores, i, value);
    }
    release(&table);
    return scores;
}

PyDoc_STRVAR(top_candidates_doc,
             "top_candidates(numbers, scores, kept, taken, deleted, t, cooldown, min_merit) -> tuple\n\n"
             "Creation's candidates (tables.top_candidates): of kept[number] for each of `numbers` (uint32 "
             "bytes) but the first, those not in the set `taken` nor in the dict `deleted` at a step fewer "
             "than `cooldown` before `t`; the top of their `scores` (-1.0 if none) and the list of those "
             "within 1e-12 of it, in order (empty if the top is below 0 or, when it is non-zero, `min_merit`).");

/* Whether kept[number] is a candidate (put in *found, borrowed): 1 or 0, or -1 and an error set. */
static int candidate(PyObject *kept, uint32_t number, PyObject *taken, PyObject *deleted, long long t,
                     long long cooldown, PyObject **found)
{
    if ((Py_ssize_t)number >= PyList_GET_SIZE(kept)) {
        PyErr_SetString(PyExc_IndexError, "a conjunction's number is past the end of those kept");
        return -1;
    }
    PyObject *conjunction = *found = PyList_GET_ITEM(kept, number);
    int in = PySet_Contains(taken, conjunction);
    if (in != 0) {
        return in < 0 ? -1 : 0;
    }
    PyObject *when = PyDict_GetItemWithError(deleted, conjunction); /* borrowed */
    if (when == NULL) {
        return PyErr_Occurred() ? -1 : 1;
    }
    long long step = PyLong_AsLongLong(when);
    if (step == -1 && PyErr_Occurred()) {
        return -1;
    }
    return t - step < cooldown ? 0 : 1;
}

/* The score at place `at` of the list `scores` into *score: 0, or -1 and an error set. */
static int score_at(PyObject *scores, Py_ssize_t at, double *score)
{
    if (at >= PyList_GET_SIZE(scores)) {
        PyErr_SetString(PyExc_IndexError, "fewer scores than numbers");
        return -1;
    }
    *score = PyFloat_AsDouble(PyList_GET_ITEM(scores, at));
    return *score == -1.0 && PyErr_Occurred() ? -1 : 0;
}

static PyObject *top_candidates(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("top_candidates", args, nargs, 8, 1, 4, 5) < 0) {
        return NULL;
    }
    PyObject *scores = args[1], *kept = args[2], *taken = args[3], *deleted = args[4], *conjunction;
    const char *numbers;
    Py_ssize_t size;
    if (numbers_in(args[0], "numbers", &numbers, &size) < 0) {
        return NULL;
    }
    if (!PyList_Check(kept) || !PyAnySet_Check(taken)) {
        PyErr_SetString(PyExc_TypeError, "top_candidates: kept must be a list, taken a set");
        return NULL;
    }
    long long t = PyLong_AsLongLong(args[5]), cooldown = PyLong_AsLongLong(args[6]);
    double min_merit = PyFloat_AsDouble(args[7]), top = -1.0, score;
    if (PyErr_Occurred()) {
        return NULL;
    }
    /* the top: a conjunction is tested for being a candidate only where it would raise the top so far */
    for (Py_ssize_t at = 1; at < size; at++) {
        if (score_at(scores, at, &score) < 0) {
            return NULL;
        }
        if (score > top) {
            int allowed = candidate(kept, word_at(numbers + 4 * at), taken, deleted, t, cooldown, &conjunction);
            if (allowed < 0) {
                return NULL;
            }
            if (allowed) {
                top = score;
            }
        }
    }
    PyObject *tied = PyList_New(0);
    if (tied == NULL || top < 0.0 || (min_merit != 0.0 && top < min_merit)) {
        return tied == NULL ? NULL : Py_BuildValue("(dN)", top, tied);
    }
    for (Py_ssize_t at = 1; at < size; at++) {
        if (score_at(scores, at, &score) < 0) {
            Py_DECREF(tied);
            return NULL;
        }
        if (score >= top - 1e-12) {
            int allowed = candidate(kept, word_at(numbers + 4 * at), taken, deleted, t, cooldown, &conjunction);
            if (allowed < 0 || (allowed && PyList_Append(tied, conjunction) < 0)) {
                Py_DECREF(tied);
                return NULL;
            }
        }
    }
    return Py_BuildValue("(dN)", top, tied);
}

PyDoc_STRVAR(untrack_doc,
             "untrack(object) -> None\n\n"
             "Stop the cyclic garbage collector tracking `object`, which must be in no reference cycle "
             "(tables.untrack: a kept conjunction, a set of terms); reference counting frees it as before.");

static PyObject *untrack(PyObject *module, PyObject *object)
{
    if (PyObject_IS_GC(object) && PyObject_GC_IsTracked(object)) {
        PyObject_GC_UnTrack(object);
    }
    Py_RETURN_NONE;
}

/* The interned name of a conjunction's tuple of terms (set in PyInit__tables). */
static PyObject *terms_name = NULL;

PyDoc_STRVAR(kept_conjunction_doc,
             "kept_conjunction(cls, terms) -> cls\n\n"
             "The conjunction of `terms`, a tuple of distinct terms, in that order, as cls.of_distinct makes it "
             "(cls: a subclass of frozenset with a `terms` slot), then untracked with its tuple: it is kept for good "
             "and holds interned terms only (tables.kept_conjunction).");

static PyObject *kept_conjunction(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "kept_conjunction takes 2 arguments");
        return NULL;
    }
    PyObject *cls = args[0], *terms = args[1];
    if (!PyType_Check(cls) || (PyTypeObject *)cls == &PyFrozenSet_Type ||
        !PyType_IsSubtype((PyTypeObject *)cls, &PyFrozenSet_Type)) {
        PyErr_SetString(PyExc_TypeError, "kept_conjunction: cls must be a subclass of frozenset");
        return NULL;
    }
    if (!PyTuple_CheckExact(terms)) {
        PyErr_SetString(PyExc_TypeError, "kept_conjunction: terms must be a tuple");
        return NULL;
    }
    /* frozenset.__new__(cls, terms), as of_distinct calls it */
    PyObject *arguments = PyTuple_Pack(1, terms);
    if (arguments == NULL) {
        return NULL;
    }
    PyObject *made = PyFrozenSet_Type.tp_new((PyTypeObject *)cls, arguments, NULL);
    Py_DECREF(arguments);
    if (made == NULL) {
        return NULL;
    }
    /* object.__setattr__(made, "terms", terms): past the class's own __setattr__, which refuses */
    if (PyObject_GenericSetAttr(made, terms_name, terms) < 0) {
        Py_DECREF(made);
        return NULL;
    }
    if (PyObject_GC_IsTracked(made)) {
        PyObject_GC_UnTrack(made);
    }
    if (PyObject_GC_IsTracked(terms)) {
        PyObject_GC_UnTrack(terms);
    }
    return made;
}

/* buckets[key] += the `length` words (a new bytearray if there is none): None, or NULL and an error set. */
static PyObject *append_words(PyObject *buckets, PyObject *key, const uint32_t *words, Py_ssize_t length)
{
    PyObject *bucket = PyDict_GetItemWithError(buckets, key); /* borrowed */
    if (bucket == NULL) {
        if (PyErr_Occurred()) {
            return NULL;
        }
        PyObject *made = PyByteArray_FromStringAndSize((const char *)words, 4 * length);
        if (made == NULL) {
            return NULL;
        }
        int failed = PyDict_SetItem(buckets, key, made);
        Py_DECREF(made);
        if (failed < 0) {
            return NULL;
        }
        Py_RETURN_NONE;
    }
    if (!PyByteArray_Check(bucket)) {
        PyErr_SetString(PyExc_TypeError, "a bucket must be a bytearray of uint32 records");
        return NULL;
    }
    Py_ssize_t end = PyByteArray_GET_SIZE(bucket);
    if (PyByteArray_Resize(bucket, end + 4 * length) < 0) {
        return NULL;
    }
    memcpy(PyByteArray_AS_STRING(bucket) + end, words, 4 * (size_t)length);
    Py_RETURN_NONE;
}

PyDoc_STRVAR(append_record_doc,
             "append_record(buckets, key, number, others) -> None\n\n"
             "Append to buckets[key], a bytearray made if there is none, the uint32 record of conjunction `number` "
             "indexed under `key`: its number, how many others it has, then `others`, a list of term numbers, "
             "as count_satisfied reads them (tables.append_record).");

static PyObject *append_record(PyObject *module, PyObject *const *args, Py_ssize_t nargs)
{
    if (check_arguments("append_record", args, nargs, 4, 3, 0, 1) < 0) {
        return NULL;
    }
    PyObject *buckets = args[0], *key = args[1], *others = args[3];
    Py_ssize_t size = PyList_GET_SIZE(others), length = size + 2;
    uint32_t on_stack[64];
    uint32_t *words = length <= 64 ? on_stack : PyMem_Malloc(sizeof(uint32_t) * (size_t)length);
    if (words == NULL) {
        return PyErr_NoMemory();
    }
    PyObject *result = NULL;
    words[1] = (uint32_t)size; /* checked below, as the number of others */
    for (Py_ssize_t i = 0; i < length; i++) {
        if (i == 1) {
            if ((size_t)size > UINT32_MAX) {
                PyErr_SetString(PyExc_OverflowError, "append_record: a number beyond uint32");
                goto done;
            }
            continue;
        }
        PyObject *item = i == 0 ? args[2] : PyList_GET_ITEM(others, i - 2);
        unsigned long value = PyLong_AsUnsignedLong(item);
        if (value == (unsigned long)-1 && PyErr_Occurred()) {
            goto done;
        }
        if (value > UINT32_MAX) {
            PyErr_SetString(PyExc_OverflowError, "append_record: a number beyond uint32");
            goto done;
        }
        words[i] = (uint32_t)value;
    }
    result = append_words(buckets, key, words, length);
done:
    if (words != on_stack) {
        PyMem_Free(words);
    }
    return result;
}

static PyMethodDef methods[] = {
    {"count_satisfied", (PyCFunction)(void (*)(void))count_satisfied, METH_FASTCALL, count_satisfied_doc},
    {"count_rewarded", (PyCFunction)(void (*)(void))count_rewarded, METH_FASTCALL, count_rewarded_doc},
    {"table_numbers", (PyCFunction)(void (*)(void))table_numbers, METH_FASTCALL, table_numbers_doc},
    {"flagged", (PyCFunction)(void (*)(void))flagged, METH_FASTCALL, flagged_doc},
    {"table_sums", (PyCFunction)(void (*)(void))table_sums, METH_FASTCALL, table_sums_doc},
    {"sums_by_pool", (PyCFunction)(void (*)(void))sums_by_pool, METH_FASTCALL, sums_by_pool_doc},
    {"best", (PyCFunction)(void (*)(void))best, METH_FASTCALL, best_doc},
    {"merits", (PyCFunction)(void (*)(void))merits, METH_FASTCALL, merits_doc},
    {"top_candidates", (PyCFunction)(void (*)(void))top_candidates, METH_FASTCALL, top_candidates_doc},
    {"untrack", (PyCFunction)untrack, METH_O, untrack_doc},
    {"kept_conjunction", (PyCFunction)(void (*)(void))kept_conjunction, METH_FASTCALL, kept_conjunction_doc},
    {"append_record", (PyCFunction)(void (*)(void))append_record, METH_FASTCALL, append_record_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    "skinnerlab.subjects.skinnerbot._tables",
    "The compiled core of the learner's table passes (see tables.py).",
    -1,
    methods,
};

PyMODINIT_FUNC PyInit__tables(void)
{
    if (terms_name == NULL && (terms_name = PyUnicode_InternFromString("terms")) == NULL) {
        return NULL;
    }
    return PyModule_Create(&module);
}
