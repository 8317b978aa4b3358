#include "vitrum/layers.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace vitrum {
namespace {

// Parentheses and calls nest at most this deep, so that parsing never recurses far.
constexpr int kMaxNesting = 64;

struct Token {
    enum Kind { Name, Number, Symbol, End } kind = End;
    std::string_view text;
    std::size_t position = 0;
    double number = 0.0;
};

// What the parser builds before names are resolved: the same nodes, plus references to
// definitions by name.
struct Syntax {
    LayerOp op = LayerOp::Number;
    std::size_t position = 0;
    std::vector<int> args; // into Parser::syntax_
    double number = 0.0;
    glm::vec3 value{0.0f};
    int texture = -1;
    glm::vec2 scroll{0.0f};
    std::string reference; // a definition's name (op unused)
};

Syntax syntaxNode(LayerOp op, std::size_t position, std::vector<int> args = {}) {
    Syntax node;
    node.op = op;
    node.position = position;
    node.args = std::move(args);
    return node;
}

LayerPass pass(int colour, LayerBlend blend, int alpha = -1, bool alphaFresnel = false) {
    LayerPass p;
    p.colour = colour;
    p.blend = blend;
    p.alpha = alpha;
    p.alphaFresnel = alphaFresnel;
    return p;
}

struct Builtin {
    std::string_view name;
    LayerOp op;
};
constexpr Builtin kLayers[] = {
    {"base", LayerOp::Base},
    {"factor", LayerOp::Factor},
    {"vertex_colour", LayerOp::VertexColour},
    {"vertex_color", LayerOp::VertexColour},
    {"lighting", LayerOp::Lighting},
    {"reflection", LayerOp::Reflection},
    {"refraction", LayerOp::Refraction},
    {"transmission", LayerOp::Transmission},
    {"emissive", LayerOp::Emissive},
    {"occlusion", LayerOp::Occlusion},
};

struct Function {
    std::string_view name;
    LayerOp op;
    int minArgs, maxArgs;
};
constexpr Function kFunctions[] = {
    {"rgb", LayerOp::Rgb, 3, 3},       {"texture", LayerOp::Texture, 1, 3},
    {"lerp", LayerOp::Lerp, 3, 3},     {"fresnel", LayerOp::Fresnel, 2, 2},
    {"offset", LayerOp::Offset, 3, 3}, {"alpha", LayerOp::Alpha, 1, 1},
    {"blur", LayerOp::Blur, 2, 2},
};

std::string layerNames() {
    std::string names;
    for (const Builtin& b : kLayers)
        if (b.name != "vertex_color")
            names += (names.empty() ? "" : ", ") + std::string(b.name);
    return names;
}

class Parser {
public:
    explicit Parser(std::string_view text) : text_(text) {}

    LayerParse parse() {
        LayerParse result;
        if (!tokenize() || !parseDefinitionsAndValue() || !resolve(result.expression))
            result.problem = problem_;
        return result;
    }

private:
    bool fail(std::size_t position, std::string reason) {
        if (!problem_)
            problem_ = LayerProblem{position, std::move(reason)};
        return false;
    }

    bool tokenize() {
        std::size_t i = 0;
        while (i < text_.size()) {
            const char c = text_[i];
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
                ++i;
                continue;
            }
            Token token;
            token.position = i;
            if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
                std::size_t end = i;
                while (end < text_.size() &&
                       (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_'))
                    ++end;
                token.kind = Token::Name;
                token.text = text_.substr(i, end - i);
                i = end;
            } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
                const char* first = text_.data() + i;
                const auto [last, error] =
                    std::from_chars(first, text_.data() + text_.size(), token.number);
                if (error != std::errc() || !std::isfinite(token.number) ||
                    std::abs(token.number) > 1e30)
                    return fail(i, "'" + std::string(text_.substr(i, 12)) +
                                       "' is not a number vitrum takes (finite, at most 1e30)");
                token.kind = Token::Number;
                token.text = text_.substr(i, static_cast<std::size_t>(last - first));
                i += token.text.size();
            } else if (std::string_view("()+-*,;=").find(c) != std::string_view::npos) {
                token.kind = Token::Symbol;
                token.text = text_.substr(i, 1);
                ++i;
            } else {
                return fail(i, std::string("unexpected character '") + c + "'");
            }
            tokens_.push_back(token);
        }
        Token end;
        end.position = text_.size();
        tokens_.push_back(end);
        return true;
    }

    const Token& peek(std::size_t ahead = 0) const {
        return tokens_[std::min(next_ + ahead, tokens_.size() - 1)];
    }
    bool isSymbol(std::string_view s, std::size_t ahead = 0) const {
        return peek(ahead).kind == Token::Symbol && peek(ahead).text == s;
    }
    std::string describe(const Token& t) const {
        if (t.kind == Token::End)
            return "the end";
        std::string quoted = "'";
        quoted.append(t.text);
        return quoted += "'";
    }
    bool expect(std::string_view s) {
        if (!isSymbol(s))
            return fail(peek().position,
                        "expected '" + std::string(s) + "', found " + describe(peek()));
        ++next_;
        return true;
    }

    int add(Syntax node) {
        if (syntax_.size() >= kMaxLayerNodes)
            return fail(node.position, "more than " + std::to_string(kMaxLayerNodes) + " terms"),
                   -1;
        syntax_.push_back(std::move(node));
        return static_cast<int>(syntax_.size()) - 1;
    }

    // (NAME '=' expression ';')* expression
    bool parseDefinitionsAndValue() {
        while (peek().kind == Token::Name && isSymbol("=", 1)) {
            const Token name = peek();
            next_ += 2;
            if (definitions_.contains(std::string(name.text)))
                return fail(name.position, "'" + std::string(name.text) + "' is defined twice");
            if (isLayerOrFunction(name.text))
                return fail(name.position, "'" + std::string(name.text) +
                                               "' is a layer or function; a definition needs "
                                               "a name of its own");
            const int value = expression(0);
            if (value < 0 || !expect(";"))
                return false;
            definitions_[std::string(name.text)] = {value, name.position};
        }
        if (peek().kind == Token::End)
            return fail(peek().position, definitions_.empty()
                                             ? "the expression is empty"
                                             : "expected an expression after the definitions");
        root_ = expression(0);
        if (root_ < 0)
            return false;
        if (peek().kind != Token::End)
            return fail(peek().position,
                        "expected an operator or the end, found " + describe(peek()));
        return true;
    }

    static bool isLayerOrFunction(std::string_view name) {
        return std::any_of(std::begin(kLayers), std::end(kLayers),
                           [&](const Builtin& b) { return b.name == name; }) ||
               std::any_of(std::begin(kFunctions), std::end(kFunctions),
                           [&](const Function& f) { return f.name == name; });
    }

    // term (('+' | '-') term)*
    int expression(int depth) {
        int left = term(depth);
        while (left >= 0 && (isSymbol("+") || isSymbol("-"))) {
            const Token op = peek();
            ++next_;
            const int right = term(depth);
            if (right < 0)
                return -1;
            left = add(syntaxNode(op.text == "+" ? LayerOp::Add : LayerOp::Subtract, op.position,
                                  {left, right}));
        }
        return left;
    }

    // factor ('*' factor)*
    int term(int depth) {
        int left = factor(depth);
        while (left >= 0 && isSymbol("*")) {
            const Token op = peek();
            ++next_;
            const int right = factor(depth);
            if (right < 0)
                return -1;
            left = add(syntaxNode(LayerOp::Multiply, op.position, {left, right}));
        }
        return left;
    }

    // NUMBER | '-' NUMBER | NAME | NAME '(' arguments ')' | '(' expression ')'
    int factor(int depth) {
        if (depth >= kMaxNesting)
            return fail(peek().position,
                        "nested deeper than " + std::to_string(kMaxNesting) + " levels"),
                   -1;
        const Token t = peek();
        if (isSymbol("-") && peek(1).kind == Token::Number) {
            next_ += 2;
            Syntax n = syntaxNode(LayerOp::Number, t.position);
            n.number = -tokens_[next_ - 1].number;
            return add(n);
        }
        if (t.kind == Token::Number) {
            ++next_;
            Syntax n = syntaxNode(LayerOp::Number, t.position);
            n.number = t.number;
            return add(n);
        }
        if (isSymbol("(")) {
            ++next_;
            const int inner = expression(depth + 1);
            if (inner < 0 || !expect(")"))
                return -1;
            return inner;
        }
        if (t.kind != Token::Name)
            return fail(t.position, "expected a layer, a number or '(', found " + describe(t)), -1;
        ++next_;
        if (isSymbol("("))
            return call(t, depth);
        for (const Builtin& b : kLayers)
            if (b.name == t.text)
                return add(syntaxNode(b.op, t.position));
        if (std::any_of(std::begin(kFunctions), std::end(kFunctions),
                        [&](const Function& f) { return f.name == t.text; }))
            return fail(t.position, "'" + std::string(t.text) +
                                        "' is a function: it needs "
                                        "its arguments in parentheses"),
                   -1;
        Syntax reference = syntaxNode(LayerOp::Number, t.position);
        reference.reference = std::string(t.text);
        return add(reference);
    }

    int call(const Token& name, int depth) {
        const auto function = std::find_if(std::begin(kFunctions), std::end(kFunctions),
                                           [&](const Function& f) { return f.name == name.text; });
        if (function == std::end(kFunctions))
            return fail(name.position, "unknown function '" + std::string(name.text) +
                                           "' (functions: rgb, texture, lerp, fresnel, offset, "
                                           "alpha, blur)"),
                   -1;
        ++next_; // '('
        Syntax node = syntaxNode(function->op, name.position);
        std::vector<Token> firsts;
        while (!isSymbol(")")) {
            if (!node.args.empty()) {
                if (!isSymbol(","))
                    return fail(peek().position, "expected ',' or ')' in " +
                                                     std::string(name.text) +
                                                     "'s arguments, "
                                                     "found " +
                                                     describe(peek())),
                           -1;
                ++next_;
            }
            firsts.push_back(peek());
            const int arg = expression(depth + 1);
            if (arg < 0)
                return -1;
            node.args.push_back(arg);
        }
        ++next_; // ')'
        const int count = static_cast<int>(node.args.size());
        if (count < function->minArgs || count > function->maxArgs)
            return fail(name.position, std::string(name.text) + " takes " +
                                           (function->minArgs == function->maxArgs
                                                ? std::to_string(function->minArgs)
                                                : std::to_string(function->minArgs) + " or " +
                                                      std::to_string(function->maxArgs)) +
                                           " arguments, not " + std::to_string(count)),
                   -1;
        // rgb's and texture's arguments, and offset's scale, are constants.
        const auto constant = [&](int arg, double& out) {
            const Syntax& a = syntax_[static_cast<std::size_t>(node.args[arg])];
            if (a.op != LayerOp::Number || !a.reference.empty() || !a.args.empty())
                return fail(firsts[arg].position, std::string(name.text) + "'s argument " +
                                                      std::to_string(arg + 1) +
                                                      " must be a number");
            out = a.number;
            return true;
        };
        if (function->op == LayerOp::Rgb) {
            for (int i = 0; i < 3; ++i) {
                double v = 0.0;
                if (!constant(i, v))
                    return -1;
                node.value[i] = static_cast<float>(v);
            }
            node.args.clear();
        } else if (function->op == LayerOp::Texture) {
            double index = 0.0, du = 0.0, dv = 0.0;
            if (!constant(0, index) || (count > 1 && !constant(1, du)) ||
                (count > 2 && !constant(2, dv)))
                return -1;
            if (count == 2)
                return fail(name.position, "texture takes its index alone or with both "
                                           "scrolling speeds (du, dv), not one"),
                       -1;
            if (index < 0.0 || index != std::floor(index) || index > 1e6)
                return fail(firsts[0].position,
                            "texture's index must be a whole number from 0, not " +
                                std::string(firsts[0].text)),
                       -1;
            node.texture = static_cast<int>(index);
            node.scroll = glm::vec2(static_cast<float>(du), static_cast<float>(dv));
            node.args.clear();
        } else if (function->op == LayerOp::Offset) {
            double s = 0.0;
            if (!constant(2, s))
                return -1;
            node.value.x = static_cast<float>(s);
            node.args.pop_back();
        }
        return add(node);
    }

    // Names resolved (definitions inlined once each, cycles refused), types checked.
    bool resolve(LayerExpression& out) {
        std::vector<int> emitted(syntax_.size(), -1);
        std::map<std::string, int> definitionNodes;
        std::set<std::string> visiting;
        std::function<int(int)> emit = [&](int s) -> int {
            if (emitted[static_cast<std::size_t>(s)] >= 0)
                return emitted[static_cast<std::size_t>(s)];
            const Syntax& node = syntax_[static_cast<std::size_t>(s)];
            if (!node.reference.empty()) {
                const auto found = definitions_.find(node.reference);
                if (found == definitions_.end())
                    return fail(node.position, "unknown layer '" + node.reference +
                                                   "' (layers: " + layerNames() +
                                                   ", textures texture(i), and the "
                                                   "expression's own definitions)"),
                           -1;
                if (const auto done = definitionNodes.find(node.reference);
                    done != definitionNodes.end())
                    return done->second;
                if (visiting.contains(node.reference))
                    return fail(node.position,
                                "'" + node.reference + "' is defined through itself (a cycle)"),
                           -1;
                visiting.insert(node.reference);
                const int value = emit(found->second.first);
                visiting.erase(node.reference);
                if (value >= 0)
                    definitionNodes[node.reference] = value;
                return value;
            }
            LayerNode layer;
            layer.op = node.op;
            layer.position = node.position;
            layer.value = node.op == LayerOp::Number ? glm::vec3(static_cast<float>(node.number))
                                                     : node.value;
            layer.texture = node.texture;
            layer.scroll = node.scroll;
            for (const int arg : node.args) {
                const int a = emit(arg);
                if (a < 0)
                    return -1;
                layer.args.push_back(a);
            }
            if (!typeCheck(layer, out))
                return -1;
            out.nodes.push_back(layer);
            return emitted[static_cast<std::size_t>(s)] = static_cast<int>(out.nodes.size()) - 1;
        };
        const int root = emit(root_);
        if (root < 0)
            return false;
        // The value last: a definition may be the whole expression, emitted earlier.
        if (root != out.root()) {
            LayerNode copy = out.nodes[static_cast<std::size_t>(root)];
            out.nodes.push_back(copy);
        }
        for (const auto& [name, definition] : definitions_)
            if (!definitionNodes.contains(name))
                return fail(definition.second, "'" + name + "' is defined but never used");
        return true;
    }

    bool typeCheck(LayerNode& node, const LayerExpression& out) {
        const auto type = [&](int i) {
            return out.nodes[static_cast<std::size_t>(node.args[static_cast<std::size_t>(i)])].type;
        };
        const auto where = [&](int i) {
            return out.nodes[static_cast<std::size_t>(node.args[static_cast<std::size_t>(i)])]
                .position;
        };
        switch (node.op) {
        case LayerOp::Number:
        case LayerOp::Occlusion:
        case LayerOp::Transmission: node.type = LayerType::Scalar; return true;
        case LayerOp::Alpha:
            if (type(0) != LayerType::Colour)
                return fail(where(0), "type mismatch: alpha takes a colour, not a scalar");
            node.type = LayerType::Scalar;
            return true;
        case LayerOp::Add:
        case LayerOp::Subtract:
        case LayerOp::Multiply:
            node.type = type(0) == LayerType::Scalar && type(1) == LayerType::Scalar
                            ? LayerType::Scalar
                            : LayerType::Colour;
            return true;
        case LayerOp::Lerp:
            if (type(2) != LayerType::Colour) {
                node.type = type(0) == LayerType::Scalar && type(1) == LayerType::Scalar
                                ? LayerType::Scalar
                                : LayerType::Colour;
                return true;
            }
            return fail(where(2), "type mismatch: lerp's factor must be a scalar, not a colour "
                                  "(alpha(...) takes a colour's alpha)");
        case LayerOp::Fresnel:
            node.type = type(0) == LayerType::Scalar && type(1) == LayerType::Scalar
                            ? LayerType::Scalar
                            : LayerType::Colour;
            return true;
        case LayerOp::Offset: {
            const LayerNode& image = out.nodes[static_cast<std::size_t>(node.args[0])];
            if (image.op != LayerOp::Reflection && image.op != LayerOp::Refraction &&
                image.op != LayerOp::Texture)
                return fail(image.position, "type mismatch: offset looks up an image "
                                            "(reflection, refraction or texture(i)), and this "
                                            "is a value");
            if (type(1) != LayerType::Colour)
                return fail(where(1), "type mismatch: offset's displacement is a colour (its "
                                      "red and green), not a scalar");
            node.type = LayerType::Colour;
            return true;
        }
        case LayerOp::Blur: {
            const LayerNode& image = out.nodes[static_cast<std::size_t>(node.args[0])];
            if (image.op != LayerOp::Reflection && image.op != LayerOp::Refraction)
                return fail(image.position, "type mismatch: blur blurs a portal image "
                                            "(reflection or refraction), and this is not one");
            if (type(1) != LayerType::Scalar)
                return fail(where(1), "type mismatch: blur's roughness must be a scalar, not a "
                                      "colour (alpha(...) takes a colour's alpha)");
            node.type = LayerType::Colour;
            return true;
        }
        default: node.type = LayerType::Colour; return true;
        }
    }

    std::string_view text_;
    std::vector<Token> tokens_;
    std::size_t next_ = 0;
    std::vector<Syntax> syntax_;
    std::map<std::string, std::pair<int, std::size_t>> definitions_; // value, position
    int root_ = -1;
    std::optional<LayerProblem> problem_;
};

// The distinct texture resources of a subtree, as in layerTextureUnits: glTF texture i as i,
// the base colour texture as -1, the portal images as -2 and -3, their blurred lookups (another
// unit, with a mipmapping sampler) as -4 and -5. Each node is visited once: the expression is a
// graph (a definition used twice is one node), and a walk that revisited shared nodes would
// take exponential time through definitions of definitions.
void collectUnits(const LayerExpression& e, int node, bool baseTextured, std::set<int>& units,
                  std::vector<bool>& visited) {
    if (visited[static_cast<std::size_t>(node)])
        return;
    visited[static_cast<std::size_t>(node)] = true;
    const LayerNode& n = e.nodes[static_cast<std::size_t>(node)];
    if (n.op == LayerOp::Blur) {
        const LayerOp image = e.nodes[static_cast<std::size_t>(n.args[0])].op;
        units.insert(image == LayerOp::Reflection ? -4 : -5);
        collectUnits(e, n.args[1], baseTextured, units, visited);
        return;
    }
    switch (n.op) {
    case LayerOp::Texture: units.insert(n.texture); break;
    case LayerOp::Base:
        if (baseTextured)
            units.insert(-1);
        break;
    case LayerOp::Reflection: units.insert(-2); break;
    case LayerOp::Refraction: units.insert(-3); break;
    default: break;
    }
    for (const int arg : n.args)
        collectUnits(e, arg, baseTextured, units, visited);
}

void collectUnits(const LayerExpression& e, int node, bool baseTextured, std::set<int>& units) {
    std::vector<bool> visited(e.nodes.size(), false);
    collectUnits(e, node, baseTextured, units, visited);
}

// The glTF textures under `node`, each once, in the order a walk of its arguments first meets
// them; each node visited once (as collectUnits).
void collectTextures(const LayerExpression& e, int node, std::vector<int>& textures,
                     std::vector<bool>& visited) {
    if (node < 0 || visited[static_cast<std::size_t>(node)])
        return;
    visited[static_cast<std::size_t>(node)] = true;
    const LayerNode& n = e.nodes[static_cast<std::size_t>(node)];
    for (const int arg : n.args)
        collectTextures(e, arg, textures, visited);
    if (n.op == LayerOp::Texture &&
        std::find(textures.begin(), textures.end(), n.texture) == textures.end())
        textures.push_back(n.texture);
}

class Splitter {
public:
    Splitter(const LayerExpression& e, int units, bool baseTextured)
        : e_(e), units_(units), baseTextured_(baseTextured) {}

    LayerPasses split() {
        LayerPasses result;
        if (!chain(e_.root(), result.passes))
            result.problem = problem_;
        for (LayerPass& pass : result.passes) {
            std::vector<bool> visited(e_.nodes.size(), false);
            collectTextures(e_, pass.colour, pass.textures, visited);
            collectTextures(e_, pass.alpha, pass.textures, visited);
        }
        result.expression = std::move(e_);
        return result;
    }

private:
    const LayerNode& node(int i) const { return e_.nodes[static_cast<std::size_t>(i)]; }

    int unitsOf(const std::vector<int>& nodes) const {
        std::set<int> units;
        for (const int n : nodes)
            if (n >= 0)
                collectUnits(e_, n, baseTextured_, units);
        return static_cast<int>(units.size());
    }
    bool fits(const std::vector<int>& nodes) const { return unitsOf(nodes) <= units_; }

    bool fail(const LayerNode& at, std::string reason) {
        problem_ = LayerProblem{at.position, std::move(reason)};
        return false;
    }

    // Appends `tail`'s passes to `head`, joined by `blend`: possible when `tail` is one pass,
    // or a chain of sums joined by a sum or difference, or of products joined by a product.
    static bool append(std::vector<LayerPass>& head, std::vector<LayerPass> tail,
                       LayerBlend blend) {
        const LayerBlend inner = blend == LayerBlend::Subtract ? LayerBlend::Add : blend;
        for (std::size_t i = 1; i < tail.size(); ++i)
            if (tail[i].blend != inner)
                return false;
        for (LayerPass& pass : tail) {
            pass.blend = blend;
            head.push_back(pass);
        }
        return true;
    }

    // The operands of the sum or product `n` together with those of the same operator under
    // it, in order: a sum or product of many is split by what fits a pass, whatever its
    // parentheses (both operators are associative and commutative).
    void operands(int n, LayerOp op, std::vector<int>& out) const {
        // Shared definitions expand here (x * x is two terms): past the cap the walk stops.
        if (out.size() > kMaxLayerNodes)
            return;
        if (node(n).op != op) {
            out.push_back(n);
            return;
        }
        for (const int arg : node(n).args)
            operands(arg, op, out);
    }

    // A node for the sum or product of `terms`, added to the expression.
    int combined(const std::vector<int>& terms, const LayerNode& op) {
        int acc = terms[0];
        for (std::size_t i = 1; i < terms.size(); ++i) {
            LayerNode n;
            n.op = op.op;
            n.position = op.position;
            n.args = {acc, terms[i]};
            n.type = node(acc).type == LayerType::Scalar && node(terms[i]).type == LayerType::Scalar
                         ? LayerType::Scalar
                         : LayerType::Colour;
            e_.nodes.push_back(n);
            acc = static_cast<int>(e_.nodes.size()) - 1;
        }
        return acc;
    }

    bool sumOrProduct(int n, std::vector<LayerPass>& out) {
        const LayerNode at = node(n);
        const LayerBlend blend = at.op == LayerOp::Add ? LayerBlend::Add : LayerBlend::Modulate;
        std::vector<int> terms;
        operands(n, at.op, terms);
        if (terms.size() > kMaxLayerNodes)
            return fail(at, std::string(at.op == LayerOp::Add ? "'+'" : "'*'") + " has more than " +
                                std::to_string(kMaxLayerNodes) +
                                " terms once its definitions are expanded");
        // Consecutive operands share a pass while their units fit.
        std::vector<std::vector<int>> groups{{}};
        for (const int term : terms) {
            std::vector<int> grown = groups.back();
            grown.push_back(term);
            if (!groups.back().empty() && !fits(grown))
                groups.push_back({term});
            else
                groups.back() = grown;
        }
        std::vector<std::vector<LayerPass>> chains;
        for (const std::vector<int>& group : groups) {
            std::vector<LayerPass> c;
            if (group.size() > 1)
                c.push_back(pass(combined(group, at), LayerBlend::Replace));
            else if (!chain(group[0], c))
                return false;
            chains.push_back(std::move(c));
        }
        // The one chain that cannot follow others goes first; two cannot be formed (Eq. 4).
        std::size_t head = 0;
        int heads = 0;
        for (std::size_t i = 0; i < chains.size(); ++i) {
            std::vector<LayerPass> probe;
            if (!append(probe, chains[i], blend)) {
                head = i;
                ++heads;
            }
        }
        if (heads > 1)
            return fail(at, std::string(at.op == LayerOp::Add ? "'+'" : "'*'") +
                                " joins terms that each need passes of their own (" +
                                std::to_string(unitsOf({at.args[0]})) + " and " +
                                std::to_string(unitsOf({at.args[1]})) + " texture units, " +
                                std::to_string(units_) +
                                " a pass), which framebuffer blending cannot combine (the "
                                "paper's Eq. 4); group the expression so that one side fits a "
                                "pass, or allow more units");
        out = chains[head];
        for (std::size_t i = 0; i < chains.size(); ++i)
            if (i != head)
                append(out, chains[i], blend);
        return true;
    }

    // The passes of node `n`, appended to `out`: made once a node (a shared definition is
    // split once) and at most kMaxPasses.
    bool chain(int n, std::vector<LayerPass>& out) {
        auto found = chains_.find(n);
        if (found == chains_.end()) {
            std::vector<LayerPass> made;
            if (!chainOf(n, made))
                return false;
            if (made.size() > kMaxPasses)
                return fail(node(n), "needs more than " + std::to_string(kMaxPasses) +
                                         " passes of " + std::to_string(units_) + " texture units");
            found = chains_.emplace(n, std::move(made)).first;
        }
        out.insert(out.end(), found->second.begin(), found->second.end());
        return true;
    }

    bool chainOf(int n, std::vector<LayerPass>& out) {
        if (fits({n})) {
            out.push_back(pass(n, LayerBlend::Replace));
            return true;
        }
        const LayerNode at = node(n);
        switch (at.op) {
        case LayerOp::Add:
        case LayerOp::Multiply: return sumOrProduct(n, out);
        case LayerOp::Subtract: {
            std::vector<LayerPass> right;
            if (!chain(at.args[0], out) || !chain(at.args[1], right))
                return false;
            if (!append(out, right, LayerBlend::Subtract))
                return fail(at, "'-' subtracts a term that needs passes of its own and is not "
                                "a sum (" +
                                    std::to_string(unitsOf({at.args[1]})) + " texture units, " +
                                    std::to_string(units_) +
                                    " a pass), which framebuffer blending cannot subtract "
                                    "(the paper's Eq. 4)");
            return true;
        }
        case LayerOp::Lerp:
        case LayerOp::Fresnel: {
            const bool lerp = at.op == LayerOp::Lerp;
            const int a = at.args[0], b = at.args[1], t = lerp ? at.args[2] : -1;
            // F (1 − α) + C α with C = b, α = t (or 1 − F) after a's passes; or C = a,
            // α = 1 − t (or F) after b's.
            for (const bool second : {true, false}) {
                const int blended = second ? b : a;
                if (!fits({blended, t}))
                    continue;
                if (!chain(second ? a : b, out))
                    return false;
                LayerPass blend = pass(blended, LayerBlend::Alpha, t, !lerp);
                blend.complement = lerp != second;
                out.push_back(blend);
                return true;
            }
            return fail(at, std::string(lerp ? "lerp" : "fresnel") +
                                " needs one of its colours (with its factor) in one pass, and "
                                "each needs more than " +
                                std::to_string(units_) + " texture units");
        }
        default:
            return fail(at, "this term alone needs " + std::to_string(unitsOf({n})) +
                                " texture units in one pass, more than the " +
                                std::to_string(units_) + " a pass has");
        }
    }

    static constexpr std::size_t kMaxPasses = 64;

    LayerExpression e_;
    int units_;
    bool baseTextured_;
    std::map<int, std::vector<LayerPass>> chains_; // by node, once made
    std::optional<LayerProblem> problem_;
};

} // namespace

LayerParse parseLayers(std::string_view text) { return Parser(text).parse(); }

std::optional<LayerProblem> checkLayers(const LayerExpression& expression, const Material& material,
                                        std::size_t textureCount) {
    const bool portal =
        material.kind == MaterialKind::Mirror || material.kind == MaterialKind::Glass;
    for (const LayerNode& node : expression.nodes) {
        if (node.op == LayerOp::Reflection && !portal)
            return LayerProblem{node.position,
                                std::string("reflection: only mirrors and glass have portal "
                                            "images, and this material is ") +
                                    toString(material.kind)};
        if ((node.op == LayerOp::Refraction || node.op == LayerOp::Fresnel) &&
            material.kind != MaterialKind::Glass)
            return LayerProblem{
                node.position,
                std::string(node.op == LayerOp::Refraction ? "refraction" : "fresnel") +
                    ": only glass refracts, and this material is " + toString(material.kind)};
        if (node.op == LayerOp::Texture && static_cast<std::size_t>(node.texture) >= textureCount)
            return LayerProblem{node.position, "texture " + std::to_string(node.texture) +
                                                   " does not exist (the scene has " +
                                                   std::to_string(textureCount) + " textures)"};
    }
    return std::nullopt;
}

std::string builtinLayers(const Material& material) {
    switch (material.kind) {
    case MaterialKind::Unlit: return "base";
    case MaterialKind::Lit: return "base * lighting";
    case MaterialKind::Mirror: return "factor * reflection";
    case MaterialKind::Glass:
        return material.transmission < 1.0f
                   ? "lerp(base * lighting, fresnel(reflection, factor * refraction), "
                     "transmission)"
                   : "fresnel(reflection, factor * refraction)";
    }
    return "base";
}

LayerExpression bindLayers(const LayerExpression& expression, const Material& material) {
    LayerExpression bound;
    std::vector<int> index(expression.nodes.size());
    const auto add = [&](LayerNode node) {
        bound.nodes.push_back(std::move(node));
        return static_cast<int>(bound.nodes.size()) - 1;
    };
    for (std::size_t i = 0; i < expression.nodes.size(); ++i) {
        LayerNode node = expression.nodes[i];
        for (int& arg : node.args)
            arg = index[static_cast<std::size_t>(arg)];
        if (node.op == LayerOp::Emissive) {
            LayerNode factor = node;
            factor.op = LayerOp::Rgb;
            factor.value = material.emissiveFactor;
            if (material.emissiveTexture < 0) {
                node = factor;
            } else {
                LayerNode map = node;
                map.op = LayerOp::Texture;
                map.texture = material.emissiveTexture;
                node.op = LayerOp::Multiply;
                node.args = {add(factor), add(map)};
            }
        } else if (node.op == LayerOp::Occlusion) {
            if (material.occlusionTexture < 0) {
                node.op = LayerOp::Number;
                node.value = glm::vec3(1.0f);
            } else {
                node.op = LayerOp::Texture;
                node.texture = material.occlusionTexture;
                node.red = true;
            }
        }
        index[i] = add(std::move(node));
    }
    return bound;
}

bool layersBlur(const LayerExpression& expression, bool refraction) {
    const LayerOp image = refraction ? LayerOp::Refraction : LayerOp::Reflection;
    return std::any_of(expression.nodes.begin(), expression.nodes.end(), [&](const LayerNode& n) {
        return n.op == LayerOp::Blur &&
               expression.nodes[static_cast<std::size_t>(n.args[0])].op == image;
    });
}

std::string layersOf(const Material& material) {
    return material.layers.empty() ? builtinLayers(material) : material.layers;
}

std::string describeLayerProblem(const LayerProblem& problem) {
    return "extras.vitrum.layers, column " + std::to_string(problem.position + 1) + ": " +
           problem.reason;
}

int layerTextureUnits(const LayerExpression& expression, int node, bool baseTextured) {
    std::set<int> units;
    collectUnits(expression, node, baseTextured, units);
    return static_cast<int>(units.size());
}

LayerPasses splitLayers(const LayerExpression& expression, int units, bool baseTextured) {
    return Splitter(expression, units, baseTextured).split();
}

} // namespace vitrum
